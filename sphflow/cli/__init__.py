"""The ``sphflow`` command: typer commands (:mod:`sphflow.cli.app` and its sub-modules) and terminal output."""
