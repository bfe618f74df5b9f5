"""Recorder: frames appended to a netCDF4 file as the run goes, finished by an atomic rename.

While running the data sit in ``<name>.nc.part``, synced to disk after every frame, so a crash
keeps every frame written before it. ``finish`` sets the final attributes and renames the file
to ``<name>.nc``: a reader never sees a half-written final dataset. (The caller may keep it as
``.part``: a run that did not complete leaves a dataset already at ``<name>.nc`` in place.)
"""
from __future__ import annotations

import os
from pathlib import Path

import netCDF4
import numpy as np

from .atomic import move_into_place
from ..errors import RUNNING, CaseError
from ..plugin import Variable

PARTICLE_DIM = "particle"  # the dimension of every per-particle variable (snapshots, set flags)
SNAPSHOT_TIME = "snapshot_time"  # the snapshots' own time axis (before issue 19 they were on the frames' "time")
SNAPSHOT_FIELDS = {
    "x": ("m", "particle position", True),
    "v": ("m s-1", "particle velocity", True),
    "rho": ("kg m-3", "particle density", False),
    "p": ("Pa", "particle pressure", False),
}


class Recorder:
    def __init__(self, path: Path, variables: dict[str, Variable], attrs: dict, snapshot_shape: tuple[int, int] | None,
                 resume: bool = False, particle_sets: tuple[np.ndarray, tuple[str, ...]] | None = None,
                 surface_flags: bool = False):
        """``resume``: reopen the dataset an interrupted run left (``.part``, or the finished
        file, which goes back to ``.part``) and write on from the frame its checkpoint names.
        ``particle_sets``: (set index per particle, in snapshot order; set names), written with
        the snapshots as the CF flag variable ``particle_set``. ``surface_flags``: the snapshots
        also hold ``free_surface``, per snapshot, the free surface a shift detected (0 inside, 1 within
        the kernel support of the surface, 2 on it; walls 0). Snapshots lie on their own time axis,
        ``snapshot_time``; read them with :func:`snapshots`."""
        self.path = Path(path)
        self.part = part_path(self.path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.snapshots = snapshot_shape is not None
        if resume:
            if not self.part.exists():
                os.replace(self.path, self.part)
            self.ds = _reopen(self.part, attrs["case"])
            self._set_attrs({"status": RUNNING})
            return
        self.ds = netCDF4.Dataset(self.part, "w", format="NETCDF4")
        self.ds.createDimension("time", None)
        t = self.ds.createVariable("time", "f8", ("time",))
        t.units, t.long_name = "s", "simulated time"
        for name, var in variables.items():
            for axis, values in var.coords.items():
                self._axis(axis, values)
            nc = self.ds.createVariable(name, "f8", ("time", *var.coords), fill_value=np.nan)
            nc.units, nc.long_name = var.units, var.long_name
            if var.error_of:
                nc.error_of = var.error_of
        if self.snapshots:
            n, dim = snapshot_shape
            self.ds.createDimension(PARTICLE_DIM, n)
            self.ds.createDimension("dim", dim)
            self.ds.createDimension(SNAPSHOT_TIME, None)
            ts = self.ds.createVariable(SNAPSHOT_TIME, "f8", (SNAPSHOT_TIME,))
            ts.units, ts.long_name = "s", "simulated time of the particle snapshots"
            for name, (units, long_name, vector) in SNAPSHOT_FIELDS.items():
                dims = (SNAPSHOT_TIME, PARTICLE_DIM, "dim") if vector else (SNAPSHOT_TIME, PARTICLE_DIM)
                nc = self.ds.createVariable(name, "f8", dims, zlib=True, complevel=1, fill_value=np.nan)
                nc.units, nc.long_name = units, long_name
            if particle_sets is not None:
                ids, names = particle_sets
                nc = self.ds.createVariable("particle_set", "i1", (PARTICLE_DIM,))
                nc[:] = ids
                nc.long_name = "particle set of each particle"
                nc.flag_values = np.arange(len(names), dtype=np.int8)
                nc.flag_meanings = " ".join(names)
            if surface_flags:
                nc = self.ds.createVariable("free_surface", "i1", (SNAPSHOT_TIME, PARTICLE_DIM), fill_value=np.int8(-1))
                nc.long_name = "free surface as particle shifting detected it (kernel sum below its threshold)"
                nc.flag_values = np.arange(3, dtype=np.int8)
                nc.flag_meanings = "inside near_surface on_surface"
        self._set_attrs({**attrs, "status": RUNNING})
        self.ds.sync()

    def _axis(self, name: str, values: np.ndarray) -> None:
        """A fixed coordinate of profiles (created once, shared by the profiles that use it)."""
        if name in self.ds.dimensions:
            return
        self.ds.createDimension(name, len(values))
        self.ds.createVariable(name, "f8", (name,))[:] = values

    @property
    def frames(self) -> int:
        return len(self.ds.dimensions["time"])

    @property
    def snapshot_count(self) -> int:
        return len(self.ds.dimensions[SNAPSHOT_TIME]) if SNAPSHOT_TIME in self.ds.dimensions else 0

    def append(self, t: float, values: dict[str, float], index: int | None = None) -> None:
        """Write frame ``index`` (default: the next one) and sync it to disk."""
        k = self.frames if index is None else index
        self.ds["time"][k] = t
        for name, value in values.items():
            self.ds[name][k] = value
        self.ds.sync()

    def append_snapshot(self, t: float, snapshot: dict[str, np.ndarray], index: int) -> None:
        """Write snapshot ``index`` (the particles at t) and sync it to disk."""
        self.ds[SNAPSHOT_TIME][index] = t
        for name, arr in snapshot.items():
            self.ds[name][index] = arr
        self.ds.sync()

    def _set_attrs(self, attrs: dict) -> None:
        for key, value in attrs.items():
            self.ds.setncattr(key, value if not isinstance(value, bool) else int(value))

    def finish(self, status: str, attrs: dict, into_place: bool = True) -> Path:
        """Set the final attributes and close; ``into_place``: rename to the final name."""
        self._set_attrs({**attrs, "status": status})
        self.ds.close()
        if not into_place:
            return self.part
        return move_into_place(self.part, self.path)

    def abandon(self) -> Path:
        """Close after a failed write without touching the file further; it stays ``.part``,
        as synced after its last whole frame, for ``--resume``."""
        try:
            self.ds.close()
        except (OSError, RuntimeError):
            pass  # the close flushes, and the disk that refused the write may refuse that too
        return self.part


def _reopen(part: Path, case_yaml: str) -> netCDF4.Dataset:
    """The run dataset ``part`` for appending; CaseError if it is not the dataset of this case."""
    retry = "delete it and its checkpoint and run again without --resume"
    try:
        ds = netCDF4.Dataset(part, "a")
    except OSError as exc:
        raise CaseError(f"--resume: {part} is not a readable netCDF dataset ({exc}); {retry}") from None
    if "time" not in ds.dimensions or ds.__dict__.get("case") != case_yaml:
        ds.close()
        raise CaseError(f"--resume: {part} is not the dataset of this run (no frames of this case); {retry}")
    return ds


def part_path(dataset: Path) -> Path:
    """Where the dataset is written until it is finished: ``<name>.nc.part``."""
    return dataset.with_name(dataset.name + ".part")


def run_state(path: Path) -> tuple[str, str, int] | None:
    """(case YAML, status, frames) of the run dataset at ``path``; None if there is no readable one."""
    try:
        with netCDF4.Dataset(path) as ds:
            return ds.getncattr("case"), ds.getncattr("status"), len(ds.dimensions["time"])
    except (OSError, AttributeError, KeyError):
        return None


def write_dataset(ds, path: Path) -> Path:
    """Write a whole xarray dataset to netCDF through a temporary file and a rename."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    part = path.with_name(path.name + ".part")
    ds.to_netcdf(part)
    return move_into_place(part, path)


def snapshots(ds):
    """The particle snapshots of the run dataset ``ds`` (xarray) on their own time axis
    ``snapshot_time``, with ``particle_set``; None if the run kept none. A dataset written before
    snapshots had their own axis (issue 19) held them on the frames' ``time``, NaN at the frames
    between them: its snapshots are those frames whose positions are all finite.

    ValueError if a snapshot variable is not on the dimensions a run writes it on (an edited
    file, or not a run dataset): indexing it would fail somewhere inside."""
    if "x" not in ds:
        return None
    axis = SNAPSHOT_TIME if SNAPSHOT_TIME in ds["x"].dims else "time"
    expected = {"particle_set": (PARTICLE_DIM,), "free_surface": (axis, PARTICLE_DIM), **{
        name: (axis, PARTICLE_DIM, "dim") if vector else (axis, PARTICLE_DIM)
        for name, (_, _, vector) in SNAPSHOT_FIELDS.items()}}
    for name, dims in expected.items():
        if name in ds and ds[name].dims != dims:
            raise ValueError(f"'{name}' has dimensions ({', '.join(ds[name].dims)}), a run writes it on "
                             f"({', '.join(dims)})")
    snaps = ds[[name for name in expected if name in ds]]
    if axis == SNAPSHOT_TIME:
        return snaps
    x = snaps["x"].values
    written = np.flatnonzero(np.isfinite(x.reshape(len(x), -1)).all(axis=1))
    return snaps.isel(time=written).rename({"time": SNAPSHOT_TIME})
