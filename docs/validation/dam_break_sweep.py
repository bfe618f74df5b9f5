"""Print a dam-break sweep's runs as one table: the swept values, the front error against the
experiments' mean at T = 1, 2, 3 and its largest |value| over the compared frames, the walls'
count, the wall time and how the run ended.

    python docs/validation/dam_break_sweep.py SWEEP_DIR

Each run's dataset is runs/<id>.nc (a run that stopped early: its frames up to there); its
outcome is runs/<id>.outcome.json. `sphflow report SWEEP_DIR --accuracy surge_front_error` draws
the same runs' largest error against wall time (pareto.png).
"""
import json
import sys
from pathlib import Path

import numpy as np
import xarray as xr

from dam_break_front import TIMES, at, per_particle_step
from sphflow.sweep.manifest import Manifest

TIME_SCALE = "surge_time"  # T = t sqrt(2 g / L) at each frame


def readable(value) -> str:
    """A swept value as the table shows it: a plugin choice by its name, null as none."""
    if isinstance(value, dict):
        return value["name"]
    return "none" if value is None else str(value)


def row(out: Path, record) -> list[str]:
    ds = xr.open_dataset(out / "runs" / f"{record.id}.nc")
    outcome = json.loads((out / "runs" / f"{record.id}.outcome.json").read_text())
    errors = []
    for T in TIMES:
        t, _, err = at(ds, T)
        errors.append(f"{100 * err:+.1f}%" if abs(t - T) < 0.05 and np.isfinite(err) else "-")
    error = ds.surge_front_error.values
    k = int(np.nanargmax(np.abs(error))) if np.isfinite(error).any() else None
    largest = f"{100 * error[k]:+.1f}% (T = {float(ds[TIME_SCALE][k]):.1f})" if k is not None else "-"
    ended = outcome["status"]
    if ended != "completed":
        scale = float(ds[TIME_SCALE][-1] / ds.time[-1])
        ended += f" at T = {outcome['t'] * scale:.2f} ({outcome['message'].split(':')[0]})"
    return [*(readable(v) for v in record.values.values()), *errors, largest,
            f"{float(ds.wall_penetration.max()):.2f} dx / {int(ds.particles_outside.max())}",
            f"{float(ds.attrs['wall_time_s']):.0f}", f"{per_particle_step(ds):.2g}", ended]


def main(folder: str) -> None:
    out = Path(folder)
    records = list(Manifest.load(out).runs.values())
    keys = list(records[0].values)
    print("| " + " | ".join(keys + ["T = 1", "T = 2", "T = 3", "largest over T >= 1",
                                    "deepest past a wall / particles past", "wall s", "us a particle-step",
                                    "ended"]) + " |")
    print("|" + "---|" * (len(keys) + 8))
    for cells in sorted(row(out, r) for r in records):
        print("| " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main(sys.argv[1])
