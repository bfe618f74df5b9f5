"""``DIR/manifest.json``: one record per run of a sweep (id, grid values, status, wall time, log),
rewritten atomically on every change; checked whole when read, so a damaged or foreign file is
refused as bad input. :func:`prepare` lays out a sweep folder and keeps the records of the runs
that finished.
"""
from __future__ import annotations

import hashlib
import itertools
import json
from collections import Counter
from dataclasses import MISSING, asdict, dataclass, fields, replace
from pathlib import Path
from typing import Any

import netCDF4

from ..io.atomic import write_atomic
from ..errors import FINISHED, SWEEP_STATUSES, CaseError
from .spec import Sweep


@dataclass
class Record:
    id: str
    index: list[int]
    values: dict[str, Any]
    log: str  # relative to the sweep folder
    status: str = "pending"
    wall_time_s: float | None = None  # of the child process, start-up included
    message: str = ""


@dataclass
class Manifest:
    path: Path
    sweep: str
    axes: list[dict[str, list]]  # Axis.values of each axis
    runs: dict[str, Record]

    @classmethod
    def load(cls, out_dir: Path) -> Manifest:
        """The manifest of ``out_dir``; CaseError if there is none or it is damaged."""
        path = Path(out_dir) / "manifest.json"
        if not path.is_file():
            raise CaseError(f"{out_dir}: no manifest.json: not a sweep folder")
        try:
            data = json.loads(path.read_text())
        except ValueError as exc:  # JSONDecodeError, and UnicodeDecodeError of a binary file
            problem = f"not JSON ({type(exc).__name__}: {exc})"
        else:
            problem = _manifest_problem(data)
        if problem:
            raise CaseError(f"{path}: damaged, not a sweep manifest: {problem}; delete it and run the sweep "
                            "again (its runs then run again)")
        return cls(path, data["sweep"], data["axes"], {r["id"]: Record(**r) for r in data["runs"]})

    def fingerprint(self) -> str:
        """What sweep.nc is combined from: each run's id, status and wall time."""
        runs = sorted((r.id, r.status, r.wall_time_s) for r in self.runs.values())
        return hashlib.sha256(json.dumps(runs).encode()).hexdigest()[:16]

    def save(self) -> None:
        runs = [asdict(record) for record in self.runs.values()]
        write_atomic(self.path, json.dumps({"sweep": self.sweep, "axes": self.axes, "runs": runs}, indent=1))

    def update(self, run_id: str, **fields) -> None:
        for name, value in fields.items():
            setattr(self.runs[run_id], name, value)
        self.save()

    def tally(self) -> str:
        counts = Counter(record.status for record in self.runs.values())
        return f"{len(self.runs)} runs: " + ", ".join(f"{counts[s]} {s}" for s in SWEEP_STATUSES if counts[s])


RECORD_TYPES = {"id": str, "index": list, "values": dict, "log": str, "status": str, "wall_time_s": (int, float),
                "message": str}  # the JSON types of Record's fields (wall_time_s may also be null)


def _manifest_problem(data) -> str:
    """What makes ``data`` not a manifest :meth:`Manifest.save` wrote ("" if nothing): its
    shape, its types, each run's place on the grid; so a hand-edited or foreign file is
    refused here, as bad input, not later as a traceback in status, report or combine."""
    if not isinstance(data, dict) or not {"sweep", "axes", "runs"} <= set(data):
        return "expected a JSON object with the keys sweep, axes and runs"
    if not isinstance(data["sweep"], str):
        return "'sweep' is not the path of a sweep file"
    axes = data["axes"]
    if not isinstance(axes, list) or not all(isinstance(axis, dict) and axis and all(
            isinstance(values, list) and values for values in axis.values()) for axis in axes):
        return "'axes' is not a list of mappings of keys to lists of values"
    if not isinstance(data["runs"], list):
        return "'runs' is not a list of run records"
    shape = [len(next(iter(axis.values()))) for axis in axes]
    keys = {key for axis in axes for key in axis}
    for i, run in enumerate(data["runs"], 1):
        problem = _record_problem(run, shape, keys)
        if problem:
            return f"run {i}: {problem}"
    if len({run["id"] for run in data["runs"]}) != len(data["runs"]):
        return "a run id is listed twice"
    return ""


def _record_problem(run, shape: list[int], keys: set[str]) -> str:
    required = [f.name for f in fields(Record) if f.default is MISSING]
    if not isinstance(run, dict) or not set(required) <= set(run) <= set(RECORD_TYPES):
        return f"expected an object with the keys {', '.join(required)} and at most {', '.join(RECORD_TYPES)}"
    for name, value in run.items():
        if name == "wall_time_s" and value is None:
            continue
        if not isinstance(value, RECORD_TYPES[name]) or isinstance(value, bool):
            return f"'{name}' has the wrong type ({type(value).__name__})"
    if run.get("status", "pending") not in SWEEP_STATUSES:
        return f"status '{run['status']}' is not one sphflow writes ({', '.join(SWEEP_STATUSES)})"
    index = run["index"]
    if len(index) != len(shape) or not all(type(i) is int and 0 <= i < n for i, n in zip(index, shape)):
        return f"index {json.dumps(index)} is not a place on the grid of 'axes' ({' x '.join(map(str, shape))})"
    if set(run["values"]) != keys:
        return "'values' does not give a value for each key of 'axes'"
    return ""


def dataset_status(path: Path) -> tuple[str | None, str]:
    """(status, message) a run dataset ends with, (None, '') without a readable one."""
    try:
        with netCDF4.Dataset(path) as ds:
            return ds.getncattr("status"), ds.getncattr("message")
    except (OSError, AttributeError):
        return None, ""


def _finished(record: Record, out: Path) -> bool:
    return record.status in FINISHED and dataset_status(out / "runs" / f"{record.id}.nc")[0] == record.status


def prepare(sweep: Sweep, out: Path) -> Manifest:
    """Folders, case files and the manifest; a run keeps its old record only if it finished."""
    for sub in ("cases", "runs", "logs"):
        (out / sub).mkdir(parents=True, exist_ok=True)
    for stale in itertools.chain(out.glob("*.tmp"), (out / "cases").glob("*.tmp")):
        stale.unlink()  # left by a sweep killed inside write_atomic
    before = _own_manifest(sweep, out).runs if (out / "manifest.json").exists() else {}
    records = {}
    for run in sweep.runs:
        old = before.get(run.id)
        fresh = Record(run.id, list(run.index), run.values, f"logs/{run.id}.log")
        records[run.id] = replace(old, index=fresh.index, values=run.values) if old and _finished(old, out) else fresh
        case_file = out / "cases" / f"{run.id}.yaml"
        if not case_file.exists():
            write_atomic(case_file, run.case.to_yaml())
    manifest = Manifest(out / "manifest.json", str(sweep.path.resolve()), [axis.values for axis in sweep.axes],
                        records)
    manifest.save()
    return manifest


def _own_manifest(sweep: Sweep, out: Path) -> Manifest:
    """The folder's manifest, refused if another sweep file wrote it: its runs are not these."""
    manifest = Manifest.load(out)
    if Path(manifest.sweep).resolve() != sweep.path.resolve():
        raise CaseError(f"{manifest.path}: belongs to the sweep {manifest.sweep}, not {sweep.path}; give this "
                        "sweep another --out (or delete that folder to start it over)")
    return manifest
