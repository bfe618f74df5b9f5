"""``sphflow reference``: independent continuum reference solutions (needs the 'reference' extra).

Registered in :mod:`sphflow.cli.app` as a sub-command group; scikit-fem loads only when a command runs.
"""
from __future__ import annotations

from pathlib import Path

import typer

from .console import fail

app = typer.Typer(no_args_is_help=True, help="Continuum reference solutions to judge the SPH runs by.")


@app.command()
def stretch(
    out_file: Path = typer.Option(..., "--out", help="netCDF file for the reference (t A0 in [0, 1] every 0.01)"),
    levels: int = typer.Option(3, min=2, max=5, help="levels of the convergence study (mesh and dt halved each)"),
    cells: int = typer.Option(8, min=2, help="cells a side of the coarsest quarter mesh"),
    dt: float = typer.Option(0.01, help="time step of the coarsest level [s]; must divide 0.01"),
):
    """The stretching square (PHYSICS.md test B) by Lagrangian P2-P1 finite elements, with its convergence study."""
    if not 0 < dt <= 0.01 or abs(round(0.01 / dt) * dt - 0.01) > 1e-12:
        fail(f"--dt {dt}: must divide the output interval 0.01 s")
    if out_file.is_dir():
        fail(f"--out {out_file}: is a folder; give a file such as {out_file / 'stretch_continuum.nc'}")
    try:
        from ..continuum.study import convergence_study
    except ImportError as exc:
        fail(f"the continuum solver needs scikit-fem ({exc}); install it with: pip install 'sphflow[reference]'")
    from ..continuum.stretch import Stretch
    from ..io.output import write_dataset

    print(write_dataset(convergence_study(Stretch(), cells, dt, levels), out_file))
