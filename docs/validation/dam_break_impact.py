"""Print the dam-break impact's figures against Buchner's record, from one or more run datasets.

    python docs/validation/dam_break_impact.py runs/dam_break_impact.nc [more.nc ...]

For each dataset (its H/dx from its resolved case): the impact time, peak and plateau of the
far-wall sensor (``impact_figures``: p / (rho g H) first reaching 0.1; the largest within T = 1
after; the mean over T = 3.5-5), beside the same figures of Buchner's record in both
digitisations (TrixiParticles.jl's, the reference, and PySPH's); the far wall's
pressure force at its largest and over the plateau window; the particles past a wall surface,
the deepest, and the energy budget's residual over its largest flow.
"""
import sys

import numpy as np
import xarray as xr
import yaml

from sphflow.energy.budget import budget
from sphflow_std.diagnostics.dam_break_impact import PLATEAU_WINDOW, impact_figures
from sphflow_std.scenes.dam_break import IMPACT_DATA_PYSPH, impact_reference


def row(name, fig):
    return f"{name:>14} | {fig['impact_time']:6.3f} | {fig['peak']:6.3f} | {fig['plateau']:6.3f}"


def main(paths):
    print(f"{'':>14} | impact | peak   | plateau   (T = t sqrt(g/H), p / (rho g H))")
    print(row("Buchner, Trixi", impact_figures(*impact_reference())))
    print(row("Buchner, PySPH", impact_figures(*impact_reference(IMPACT_DATA_PYSPH))))
    for path in paths:
        with xr.open_dataset(path) as ds:
            case = yaml.safe_load(ds.attrs["case"])
            H_dx = case["discretization"]["resolution"] * case["scene"]["column_height"] / case["scene"]["L"]
            T, F = ds.impact_time.values, ds.far_wall_force.values
            print(row(f"H/dx {H_dx:g}", impact_figures(T, ds.impact_pressure.values)))
            plateau = (T >= PLATEAU_WINDOW[0]) & (T <= PLATEAU_WINDOW[1])
            b = budget(ds)
            print(f"{'':>14}   far wall F / (rho g H^2): largest {F.max():.3f} at T = {T[F.argmax()]:.2f}, mean over "
                  f"T = 3.5-5 {F[plateau].mean():.3f}; particles past a wall {int(ds.particles_outside.max())} "
                  f"(deepest {float(ds.wall_penetration.max()):.2f} dx); budget residual {b.residual / b.scale:+.2e} "
                  f"of {b.scale:.4g} J m-1; T reached {T[-1]:.2f}, {ds.attrs['wall_time_s']:.0f} s wall")


if __name__ == "__main__":
    main(sys.argv[1:])
