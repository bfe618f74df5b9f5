"""``DIR/sweep.nc``: the runs' datasets combined over the sweep's axes (:func:`combine`)."""
from __future__ import annotations

from pathlib import Path
from typing import Any, Callable

import numpy as np
import xarray as xr

from ..errors import CaseError
from ..io.output import PARTICLE_DIM, write_dataset
from .manifest import Manifest, Record
from .spec import COSTS, Axis, dim_name, label


def combine(out_dir: str | Path) -> Path:
    """Write ``DIR/sweep.nc`` from the manifest and the run datasets; returns its path.

    Dimensions are the sweep's axes, then ``time`` and the axes of any profiles. ``time`` is
    the *union* of the runs' output times, each snapped to 12 significant digits so that
    3 x 0.02 and 6 x 0.01 are one time; a run holds NaN at the times it did not record (a
    coarser output.every, or an early end). The union rather than the common times, so no
    recorded frame is dropped; all runs share t = 0 and their t_end. A profile axis is the
    union over runs in the same way (one axis when, as usual, every run samples the same
    points). Costs are the run datasets' own (wall time without process start-up)."""
    out = Path(out_dir)
    manifest = Manifest.load(out)
    runs = {}
    for run_id in manifest.runs:
        path = out / "runs" / f"{run_id}.nc"
        if path.exists():
            runs[run_id] = _open_run(path)
    combined = _grid_dataset(manifest, runs)
    combined.attrs["runs_fingerprint"] = manifest.fingerprint()
    return write_dataset(combined, out / "sweep.nc")


def _snap(t: np.ndarray) -> np.ndarray:
    return np.array([float(f"{x:.12g}") for x in t])


def _open_run(path: Path) -> xr.Dataset:
    """The run's scalars and profiles over time, with its attributes; whatever is per particle
    (snapshots, the particle-set flags) stays on disk: its size changes with the resolution."""
    try:
        with xr.open_dataset(path) as ds:
            recorded = ds[[name for name, var in ds.data_vars.items() if PARTICLE_DIM not in var.dims]].load()
    except (OSError, ValueError) as exc:
        raise CaseError(f"{path}: not a readable run dataset ({exc}); delete it and run the sweep again "
                        "(that run then runs again)") from None
    return recorded.assign_coords(time=_snap(recorded.time.values))


def _over_grid(records: list[Record], shape: tuple, value_of: Callable[[Record], Any], fill,
               dtype=float, tail: tuple = ()) -> np.ndarray:
    """An array over the grid (and ``tail``): each run's cell from ``value_of``, ``fill`` where it gives None."""
    out = np.full(shape + tail, fill, dtype=dtype)
    for record in records:
        value = value_of(record)
        if value is not None:
            out[tuple(record.index)] = value
    return out


def _recorded(records: list[Record], shape: tuple, dims: tuple, aligned: dict[str, xr.Dataset]) -> dict:
    """Each scalar and profile over the grid, NaN where a run has no dataset or no frame."""
    out = {}
    for name in dict.fromkeys(name for ds in aligned.values() for name in ds.data_vars):
        first = next(ds[name] for ds in aligned.values() if name in ds)

        def value_of(record):
            ds = aligned.get(record.id)
            return ds[name].values if ds is not None and name in ds else None

        out[name] = (dims + first.dims, _over_grid(records, shape, value_of, np.nan, tail=first.shape), first.attrs)
    return out


def _per_run(records: list[Record], shape: tuple, dims: tuple, runs: dict[str, xr.Dataset]) -> dict:
    """Costs and scene references (run dataset attributes), status and run id over the grid."""
    references = dict.fromkeys(name for ds in runs.values() for name in ds.attrs if name.startswith("reference_"))
    out = {}
    for name in [*COSTS, *references]:
        def value_of(record):
            return runs[record.id].attrs.get(name) if record.id in runs else None

        attrs = {"units": COSTS[name]} if name in COSTS else {}
        text = any(isinstance(ds.attrs.get(name), str) for ds in runs.values())  # reference_source
        out[name] = (dims, _over_grid(records, shape, value_of, *(("", object) if text else (np.nan,))), attrs)
    out["status"] = (dims, _over_grid(records, shape, lambda record: record.status, "", object))
    out["run_id"] = (dims, _over_grid(records, shape, lambda record: record.id, "", object))
    return out


def _grid_dataset(manifest: Manifest, runs: dict[str, xr.Dataset]) -> xr.Dataset:
    axes = [Axis(values) for values in manifest.axes]
    dims = tuple(axis.name for axis in axes)
    shape = tuple(len(axis) for axis in axes)
    records = list(manifest.runs.values())
    aligned = dict(zip(runs, xr.align(*runs.values(), join="outer")))  # the union of times and profile axes
    shared = next(iter(aligned.values()), xr.Dataset(coords={"time": np.zeros(0)})).coords
    coords = {name: (c.dims, c.values, c.attrs) for name, c in shared.items()}
    coords["time"] = ("time", shared["time"].values, {"units": "s", "long_name": "simulated time"})
    for axis in axes:
        for key, values in axis.values.items():
            coords[dim_name(key)] = (axis.name, np.asarray([label(v) for v in values]), {"sweep_key": key})
    variables = {**_recorded(records, shape, dims, aligned), **_per_run(records, shape, dims, runs)}
    attrs = {"title": "sphflow sweep", "sweep": manifest.sweep,
             "time_sampling": "union of the runs' output times; NaN where a run did not record"}
    return xr.Dataset(variables, coords, attrs)
