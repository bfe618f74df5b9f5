"""sphflow: plugin-based weakly-compressible SPH for viscous free-surface flows."""
__version__ = "0.1.0"
