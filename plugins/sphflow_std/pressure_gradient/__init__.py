"""Built-in pressure-gradient forms of the momentum equation."""
