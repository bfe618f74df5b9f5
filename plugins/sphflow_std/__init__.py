"""sphflow's built-in plugins, registered through the entry points of sphflow's pyproject.

They use only ``sphflow.plugin``, exactly as a third-party distribution would.
"""
