"""Built-in viscous."""
