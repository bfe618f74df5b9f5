"""sphflow-tait: the Tait (Cole) equation of state as a sphflow plugin.

An example of a third-party *term* distribution: it imports only :mod:`sphflow.plugin` at run
time and registers ``tait`` under the ``sphflow.equations_of_state`` entry-point group, and the
``difference`` pressure gradient under ``sphflow.pressure_gradient``, in its own
``pyproject.toml``; sphflow's core is not touched.
"""
__version__ = "0.1.0"
