"""``sphflow analyze profile``: the free-surface singularity of a case, measured on its particles;
``sphflow budget``: the energy budget of a run.

Heavy imports (numba, the pair loop) wait until the command runs, so ``sphflow --help`` stays fast.
"""
from __future__ import annotations

import math
from pathlib import Path
from typing import List, Optional

import typer
from rich.table import Table

from ..case.overrides import parse_overrides
from ..errors import CaseError
from .console import bad_input, out as out_console


def budget(runs: List[Path] = typer.Argument(..., help="run datasets (.nc) that recorded energy, energy_budget "
                                                          "and energy_rates")):
    """Where each run's kinetic and elastic energy went: the change from the first to the last frame
    against the time integrals of viscous dissipation, wall work, density diffusion and body forces."""
    from ..energy import budget as energy
    from .outputs import _open_run

    for run in runs:
        ds = _open_run(run)
        with bad_input():
            try:
                b = energy.budget(ds)
            except CaseError as exc:
                raise CaseError(f"{run}: {exc}") from None
        out_console.print(energy.table(b, f"energy budget of {run}"))


def _slope_text(slope: float, resolutions: int) -> str:
    if not math.isnan(slope):
        return f"{slope:+.3f}"
    return "needs 2 resolutions" if resolutions < 2 else "zero to roundoff"


def slope_table(ds) -> Table:
    """Slope of the surface value against h and h <div V>/mu at the surface, per operator and component."""
    label = ds.attrs["resolution_label"]
    table = Table("operator", "component", "slope", *(f"{label} = {int(r)}" for r in ds.resolution.values),
                  title=f"{ds.attrs['scene']}: <div V> at the particle nearest the free surface, t = 0",
                  caption="slope: d log|<div V>| / d log h; by resolution: h <div V> / mu [1/s]")
    for v in ds.viscous.values:
        for c in ds.component.values:
            cell = ds.sel(viscous=v, component=c)
            table.add_row(str(v), str(c), _slope_text(float(cell.slope), ds.sizes["h"]),
                          *(f"{x:.4g}" for x in cell.h_surface.values))
    return table


def profile(
    case: Path = typer.Argument(..., help="case YAML file of a scene that declares its profile axis"),
    resolutions: List[int] = typer.Option([20, 40, 80], "--resolution", help="scene resolution (repeatable)"),
    viscous: Optional[List[str]] = typer.Option(
        None, "--viscous", help="viscous operator (repeatable); default: every one with a continuous form"),
    out: Path = typer.Option(..., "--out", help="netCDF file for the profiles, surface values and slopes"),
    plot: Optional[Path] = typer.Option(None, help="PNG re-making the paper's figure 6"),
    sets: Optional[List[str]] = typer.Option(None, "--set", help="override a case key: KEY=VALUE (repeatable)"),
):
    """<div V> along the axis to the free surface at t = 0 for a series of h, and its 1/h scaling."""
    from ..analysis.profiles import plot_profiles, profile_dataset
    from .outputs import writable_file, write_netcdf, write_plot

    writable_file("--out", out, "profile.nc")
    if plot is not None:
        writable_file("--plot", plot, "profile.png")
    with bad_input():
        ds = profile_dataset(case, resolutions, viscous, parse_overrides(sets or []))
    out_console.print(slope_table(ds))
    print(write_netcdf(ds, out))
    write_plot(plot_profiles, ds, plot)
