"""Offline analyses of the continuous SPH operators (no particles, no time stepping)."""
