"""sphflow-takeda: the Takeda, Miyama & Sekiya (1994) viscous operator as a sphflow plugin.

An example of a third-party distribution: it imports only :mod:`sphflow.plugin` at run time,
registers ``takeda`` under the ``sphflow.viscous`` entry-point group in its own
``pyproject.toml``, and checks itself with :mod:`sphflow.testing`.
"""
__version__ = "0.1.0"
