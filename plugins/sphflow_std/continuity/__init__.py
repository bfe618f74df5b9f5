"""Built-in velocity-divergence forms of the continuity equation."""
