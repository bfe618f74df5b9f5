"""Sweeps: many runs of one case from a YAML grid, on a local process pool or on Dask.

A sweep file names a ``base`` case, overrides for every run (``set``), a cartesian ``grid``
and ``zip`` groups whose lists vary together. :func:`load_sweep` resolves and validates every
run's full case before anything runs. A run is named by a hash of its resolved case, so the
same case always maps to the same files and running a sweep again finds what is done.

A sweep folder DIR holds::

    manifest.json     one record per run (id, grid values, status, wall time, log),
                      rewritten atomically on every change
    cases/<id>.yaml   the resolved case of a run
    runs/<id>.nc      its run dataset
    logs/<id>.log     its stdout and stderr
    sweep.nc          the combined dataset (:func:`combine`)

Every executor calls :func:`execute`, which runs ``python -m sphflow run`` as a child process:
a timeout or a crash then fails only that run, and a pool or Dask worker only waits for it.
"""
from __future__ import annotations

import copy
import ctypes
import difflib
import fcntl
import hashlib
import itertools
import json
import math
import multiprocessing
import os
import shlex
import signal
import subprocess
import sys
import threading
import time
from collections import Counter, deque
from concurrent.futures import FIRST_COMPLETED, Executor, ProcessPoolExecutor, wait
from contextlib import contextmanager
from dataclasses import MISSING, asdict, dataclass, fields, replace
from pathlib import Path
from typing import Any, Callable, Iterator

import netCDF4
import numpy as np
import xarray as xr
import yaml
from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn
from rich.table import Table
from rich.text import Text

from .atomic import write_atomic
from .checkpoint import checkpoint_path
from .compose import Model, compose
from .config import Case, _read_yaml, _set_path, case_from_dict
from .errors import BAD_INPUT_STATUS, COMPLETED, DIVERGED, ENDINGS, FAILED, FINISHED, INTERRUPTED, IO_FAILED, CaseError
from .outcome import OUTCOME_ENV, outcome_path, read_outcome
from .outdir import dataset_lock, usable_folder
from .output import PARTICLE_DIM, write_dataset

SWEEP_KEYS = ("base", "set", "grid", "zip")
STATUSES = ("pending", "running", *ENDINGS)
STYLE = {"pending": "dim", "running": "cyan", COMPLETED: "green", FAILED: "red", DIVERGED: "yellow",
         INTERRUPTED: "magenta", IO_FAILED: "red"}
COSTS = {"wall_time_s": "s", "rhs_evaluations": "1", "n_particles": "1"}
RESERVED = {"time", "status", "run_id", *COSTS}  # names sweep.nc uses for itself
TERM_GRACE_S = 10.0  # a run stopped by SIGTERM finishes its dataset within this, or is killed
STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)  # end a sweep, its runs finishing as interrupted
PASS_ON_SIGNAL = signal.SIGUSR1  # from the sweep to its pool workers: stop your run
_PR_SET_PDEATHSIG = 1
_LIBC = ctypes.CDLL(None) if sys.platform.startswith("linux") else None


# ---------------------------------------------------------------------------------------------
# the sweep file


def dim_name(key: str) -> str:
    """The sweep.nc name of a dotted key: its last part (``discretization.resolution`` -> ``resolution``)."""
    return key.rsplit(".", 1)[-1]


@dataclass
class Axis:
    """One dimension of the sweep: a grid key, or a zip group whose keys vary together.

    Named after its first key; the other keys of a zip group become coordinates on it."""

    values: dict[str, list]  # key -> its values, all lists of one length

    @property
    def name(self) -> str:
        return dim_name(next(iter(self.values)))

    def __len__(self) -> int:
        return len(next(iter(self.values.values())))

    def point(self, i: int) -> dict[str, Any]:
        return {key: values[i] for key, values in self.values.items()}


@dataclass
class Run:
    id: str
    index: tuple[int, ...]  # position along each axis
    values: dict[str, Any]  # the grid and zip values of this run
    case: Case  # resolved, named by its id
    model: Model  # what compose made of it


@dataclass
class Sweep:
    path: Path
    axes: list[Axis]
    runs: list[Run]


def load_sweep(path: str | Path, max_runs: int | None = None) -> Sweep:
    """Read a sweep file and resolve, validate and name every run; raises CaseError.

    Every run's case is checked (and composed) here, so a bad value is refused before the
    first run starts rather than after hours of the others. A grid of more than ``max_runs``
    runs is refused before that (composing 10,000 runs takes minutes)."""
    path = Path(path)
    data = _sweep_mapping(path)
    base = _base_file(path, data["base"])
    overrides = _mapping(path, "set", data.get("set") or {})
    axes = _axes(path, data)
    _check_names(path, overrides, axes)
    size = math.prod(len(axis) for axis in axes)
    if max_runs is not None and size > max_runs:
        raise CaseError(f"{path}: the grid has {size} runs, more than {max_runs}, each a `sphflow run` process of "
                        "its own; check the grid, then give --yes to start them all")
    try:
        base_data, _ = _read_yaml(base)
    except CaseError as exc:
        raise CaseError(f"{path}: key 'base': {exc}") from None
    if not isinstance(base_data, dict):
        raise CaseError(f"{base}: a case file is a YAML mapping with keys {', '.join(Case.model_fields)}")
    if "base" in base_data and set(base_data) <= set(SWEEP_KEYS):
        raise CaseError(f"{path}: key 'base': {base} is a sweep file, not a case file; name the case file it "
                        f"starts from (its own base: {base_data['base']})")
    runs = [_run(path, base_data, overrides, axes, index)
            for index in itertools.product(*(range(len(axis)) for axis in axes))]
    _check_distinct(path, runs)
    return Sweep(path, axes, runs)


def _sweep_mapping(path: Path) -> dict:
    data, _ = _read_yaml(path)
    if not isinstance(data, dict):
        raise CaseError(f"{path}: a sweep file is a YAML mapping with keys {', '.join(SWEEP_KEYS)}")
    for key in data:
        if key not in SWEEP_KEYS:
            close = difflib.get_close_matches(str(key), SWEEP_KEYS, n=1)
            hint = f"did you mean '{close[0]}'? " if close else ""
            raise CaseError(f"{path}: unknown key '{key}': {hint}a sweep file has keys {', '.join(SWEEP_KEYS)}")
    if not isinstance(data.get("base"), str):
        raise CaseError(f"{path}: key 'base': the path of the case file the runs start from, "
                        "relative to the sweep file")
    return data


def _base_file(path: Path, base: str) -> Path:
    base_path = Path(base)
    return base_path if base_path.is_absolute() else path.parent / base_path


def _mapping(path: Path, where: str, value) -> dict:
    if not isinstance(value, dict) or not all(isinstance(k, str) for k in value):
        raise CaseError(f"{path}: {where}: expected a mapping of dotted case keys, such as fluid.nu, to values")
    return value


def _axes(path: Path, data: dict) -> list[Axis]:
    groups = data.get("zip") or []
    if not isinstance(groups, list):
        raise CaseError(f"{path}: zip: expected a list of groups, each a mapping of keys to lists of one length")
    grid = _mapping(path, "grid", data.get("grid") or {})
    axes = [_axis(path, "grid", {key: values}) for key, values in grid.items()]
    for i, group in enumerate(groups, 1):
        axes.append(_axis(path, f"zip group {i}", _mapping(path, f"zip group {i}", group)))
    return axes


def _axis(path: Path, where: str, values: dict) -> Axis:
    if not values:
        raise CaseError(f"{path}: {where} is empty")
    for key, vals in values.items():
        if not isinstance(vals, list):
            raise CaseError(f"{path}: {where} key '{key}': expected a list of values, got {vals!r}")
        if not vals:
            raise CaseError(f"{path}: {where} key '{key}': the list is empty; give at least one value")
    lengths = {key: len(vals) for key, vals in values.items()}
    if len(set(lengths.values())) > 1:
        listed = ", ".join(f"{key} has {n}" for key, n in lengths.items())
        raise CaseError(f"{path}: {where}: lists of unequal length ({listed}); the keys of a zip group vary together")
    return Axis(values)


def _check_names(path: Path, overrides: dict, axes: list[Axis]) -> None:
    """Each key once, and each gives sweep.nc a name of its own."""
    keys = [key for axis in axes for key in axis.values]
    every = [*overrides, *keys]
    for key in every:
        if every.count(key) > 1:
            raise CaseError(f"{path}: key '{key}' is given more than once across set, grid and zip")
    names = [dim_name(key) for key in keys]
    for key, name in zip(keys, names):
        if names.count(name) > 1 or name in RESERVED:
            why = "taken by another key" if names.count(name) > 1 else "reserved"
            raise CaseError(f"{path}: key '{key}': sweep.nc names each key by its last part, and '{name}' is {why}")


def _label(value) -> Any:
    """A grid value as a coordinate value: scalars as they are, anything else as flow YAML (JSON)."""
    return value if isinstance(value, (bool, int, float, str)) else json.dumps(value)


def _describe(values: dict) -> str:
    return ", ".join(f"{key} = {_label(value)}" for key, value in values.items())


def _run(path: Path, base_data: dict, overrides: dict, axes: list[Axis], index: tuple[int, ...]) -> Run:
    values = {key: value for axis, i in zip(axes, index) for key, value in axis.point(i).items()}
    where = f"{path} [{_describe(values)}]" if values else str(path)
    data = copy.deepcopy(base_data)
    for key, value in {**overrides, **values}.items():
        try:
            _set_path(data, key.split("."), value)
        except (AttributeError, IndexError, TypeError):
            raise CaseError(f"{where}: key '{key}' does not name a setting of the case") from None
    case = case_from_dict(data, where)
    try:
        model = compose(case)
    except CaseError as exc:
        raise CaseError(f"{where}: {exc}") from None
    rid = run_id(case)
    return Run(rid, index, values, case.model_copy(update={"name": rid}), model)


def run_id(case: Case) -> str:
    """First 12 hex digits of the sha256 of the resolved case (plugin options with their
    defaults, no name): the id is the content, so a sweep run again, reordered or with a
    default written out maps each case to the files it already has."""
    data = case.to_dict()
    del data["name"]
    for key, _, choice in case.plugin_choices():
        options = choice.opts.model_dump(mode="json") if choice.opts is not None else {}
        _set_path(data, key.split("."), {"name": choice.name, **options})
    return hashlib.sha256(yaml.safe_dump(data, sort_keys=True).encode()).hexdigest()[:12]


def _check_distinct(path: Path, runs: list[Run]) -> None:
    seen: dict[str, Run] = {}
    for run in runs:
        if run.id in seen:
            raise CaseError(f"{path}: [{_describe(seen[run.id].values)}] and [{_describe(run.values)}] "
                            "resolve to the same case")
        seen[run.id] = run


# ---------------------------------------------------------------------------------------------
# what a sweep will cost

@dataclass(frozen=True)
class Plan:
    """What a sweep will cost, from what compose derives of each run: a lower bound, since the
    steps are those of the largest time step (velocities and forces only shorten it)."""

    runs: int
    particle_steps: float  # sum over runs of particles x steps
    rhs_evaluations: float  # sum over runs of steps x the integrator's right-hand sides a step
    memory_bytes: int  # the largest run's particle arrays and neighbour list

    def __str__(self) -> str:
        return (f"{self.runs} run{'s' * (self.runs != 1)}, at least {self.particle_steps:.3g} particle-steps and "
                f"{self.rhs_evaluations:.3g} right-hand sides in all, up to {self.memory_bytes / 2**20:.3g} MiB a run")


def plan(sweep: Sweep) -> Plan:
    steps = [run.model.least_steps() for run in sweep.runs]
    return Plan(len(sweep.runs), sum(n * run.model.n_particles for n, run in zip(steps, sweep.runs)),
                sum(n * run.model.integrator.plugin.stages for n, run in zip(steps, sweep.runs)),
                max(run.model.memory_estimate() + int(run.model.neighbour_list_bytes()) for run in sweep.runs))


# ---------------------------------------------------------------------------------------------
# the manifest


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
        return f"{len(self.runs)} runs: " + ", ".join(f"{counts[s]} {s}" for s in STATUSES if counts[s])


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
    if run.get("status", "pending") not in STATUSES:
        return f"status '{run['status']}' is not one sphflow writes ({', '.join(STATUSES)})"
    index = run["index"]
    if len(index) != len(shape) or not all(type(i) is int and 0 <= i < n for i, n in zip(index, shape)):
        return f"index {json.dumps(index)} is not a place on the grid of 'axes' ({' x '.join(map(str, shape))})"
    if set(run["values"]) != keys:
        return "'values' does not give a value for each key of 'axes'"
    return ""


def _dataset_status(path: Path) -> tuple[str | None, str]:
    """(status, message) a run dataset ends with, (None, '') without a readable one."""
    try:
        with netCDF4.Dataset(path) as ds:
            return ds.getncattr("status"), ds.getncattr("message")
    except (OSError, AttributeError):
        return None, ""


def _finished(record: Record, out: Path) -> bool:
    return record.status in FINISHED and _dataset_status(out / "runs" / f"{record.id}.nc")[0] == record.status


def _prepare(sweep: Sweep, out: Path) -> Manifest:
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


@contextmanager
def _folder_lock(out: Path) -> Iterator[None]:
    """One sweep at a time per folder: two would run the same runs into the same files."""
    try:
        fh = open(usable_folder(out) / ".lock", "w")
    except OSError as exc:
        raise CaseError(f"--out {out}: cannot write there ({exc.strerror}); name a folder you can write to") from None
    with fh:
        try:
            fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            raise CaseError(f"{out}: another sweep is running in this folder") from None
        yield


def status_table(out_dir: str | Path) -> Table:
    """The manifest of a sweep folder as a table: one row per run."""
    manifest = Manifest.load(Path(out_dir))
    keys = [key for axis in manifest.axes for key in axis]
    table = Table("run", *keys, "status", "wall (s)", "message", "log", title=f"{manifest.sweep}: {manifest.tally()}")
    for r in manifest.runs.values():
        wall = f"{r.wall_time_s:.1f}" if r.wall_time_s is not None else ""
        table.add_row(r.id, *(str(_label(r.values[key])) for key in keys), Text(r.status, STYLE[r.status]),
                      wall, Text(r.message), r.log)
    return table


# ---------------------------------------------------------------------------------------------
# one run, in a child process


@dataclass(frozen=True)
class Job:
    run_id: str
    case_file: str
    runs_dir: str
    log_file: str
    timeout: float | None
    single_thread: bool  # NUMBA_NUM_THREADS=1: other runs share the cores

    @property
    def dataset(self) -> Path:
        return Path(self.runs_dir) / f"{self.run_id}.nc"


@dataclass(frozen=True)
class Ended:
    status: str
    message: str
    wall_time_s: float


def _die_with_parent() -> None:
    """Linux: SIGTERM this process when its parent dies, so a killed sweep stops its pool
    workers and they their runs (a run then finishes its dataset as interrupted)."""
    if _LIBC is not None:
        _LIBC.prctl(_PR_SET_PDEATHSIG, signal.SIGTERM)


class _PassOn:
    """A pool worker's handler of PASS_ON_SIGNAL, what the sweep sends its workers for each stop
    signal it receives: each is passed on, once, as SIGTERM to the `sphflow run` child running
    then (which finishes its dataset as interrupted, and aborts on a second one, as on a second
    Ctrl-C). A signal of its own, so that SIGTERM keeps its default in a worker: the pool ends a
    worker with it, and so does PR_SET_PDEATHSIG when the sweep dies."""

    def __init__(self):
        self.received = 0
        self.passed = 0
        self.child: subprocess.Popen | None = None

    def __call__(self, signum, frame) -> None:
        self.received += 1
        self.pass_on()

    def attach(self, child: subprocess.Popen | None) -> None:
        """Pass the signals to ``child`` (None: no run) from now on, and those that came while
        it started; one that came before execute began stops it starting a run at all."""
        self.child = child
        self.pass_on()

    def pass_on(self) -> None:
        while self.child is not None and self.passed < self.received:
            self.passed += 1
            self.child.send_signal(signal.SIGTERM)


_PASS_ON = _PassOn()


def _pool_worker() -> None:
    """Initializer of a local pool worker: it dies with the sweep, and sits in a process group of
    its own with its runs, so that a Ctrl-C at the terminal reaches only the sweep, which
    passes it on once to each worker and they to their run."""
    _die_with_parent()
    os.setpgid(0, 0)
    signal.signal(PASS_ON_SIGNAL, _PASS_ON)


def execute(job: Job) -> Ended:
    """Run one case as ``python -m sphflow run`` with its output logged, within the timeout.

    The log file stays locked while the child lives (the child holds it as stdout), so a
    rerun of a run whose child outlived a killed sweep waits for it instead of writing the
    same files beside it."""
    start = time.perf_counter()
    if _PASS_ON.received:  # a pool worker handed this job as the sweep was being stopped
        return Ended(INTERRUPTED, "the sweep was stopped before this run started", 0.0)
    env = {**os.environ, OUTCOME_ENV: str(outcome_path(job.dataset)),
           **({"NUMBA_NUM_THREADS": "1"} if job.single_thread else {})}
    cmd = [sys.executable, "-m", "sphflow", "run", job.case_file, "--out", job.runs_dir]
    with open(job.log_file, "a") as log:
        fcntl.flock(log, fcntl.LOCK_EX)
        log.truncate(0)
        try:
            cmd += _resume_or_clear(job.dataset)
        except CaseError as exc:  # another process writes this dataset
            return Ended(FAILED, str(exc), time.perf_counter() - start)
        log.write(shlex.join(cmd) + "\n")
        log.flush()
        child = subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=log, stderr=subprocess.STDOUT, env=env,
                                 preexec_fn=_die_with_parent)
        _PASS_ON.attach(child)
        try:
            code = _wait(child, job.timeout)
        finally:
            _PASS_ON.attach(None)
    status, message = _outcome(job, code)
    return Ended(status, message, time.perf_counter() - start)


def _resume_or_clear(dataset: Path) -> list[str]:
    """``["--resume"]`` after an interrupted or killed attempt (it left a checkpoint), else
    the files of the last attempt removed, under the dataset's lock: a `sphflow run` writing
    there keeps its files (CaseError). The child takes the lock again for its whole run."""
    part = dataset.with_name(dataset.name + ".part")
    with dataset_lock(dataset):
        outcome_path(dataset).unlink(missing_ok=True)  # the last attempt's: this one writes its own
        if checkpoint_path(dataset).exists() and (dataset.exists() or part.exists()):
            return ["--resume"]
        for leftover in (dataset, part):
            leftover.unlink(missing_ok=True)
        return []


def _wait(child: subprocess.Popen, timeout: float | None) -> int | None:
    """The child's exit code, or None if it ran over ``timeout``: then SIGTERM lets it finish
    its dataset as interrupted, and SIGKILL follows if it does not within TERM_GRACE_S."""
    try:
        return child.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        child.terminate()
        try:
            child.wait(timeout=TERM_GRACE_S)
        except subprocess.TimeoutExpired:
            child.kill()
            child.wait()
        return None


def _outcome(job: Job, code: int | None) -> tuple[str, str]:
    """(status, message) of the run from the outcome record its child wrote (sphflow.outcome);
    without one that matches its exit code, the child was killed or did not get to its end."""
    if code is None:
        return FAILED, f"timed out after {job.timeout:g} s"
    record = read_outcome(outcome_path(job.dataset))
    if record is None or record.exit_code != code:
        return FAILED, _without_record(code)
    if record.status == BAD_INPUT_STATUS:
        return FAILED, f"sphflow run exited with status {code}; see the log: {record.message}"
    return record.status, record.message


def _without_record(code: int) -> str:
    if code < 0:
        return f"sphflow run was killed by {signal.Signals(-code).name} before it recorded an outcome; see the log"
    return f"sphflow run exited with status {code} without recording an outcome; see the log"


# ---------------------------------------------------------------------------------------------
# running a sweep


class SweepInterrupted(Exception):
    """A stop signal ended the sweep; the manifest holds what each stopped run's dataset says."""

    def __init__(self, signum: int, tally: str = ""):
        self.signum = signum
        super().__init__(f"the sweep was stopped by {signal.Signals(signum).name}" + (f" ({tally})" if tally else "")
                         + "; run the same command again to resume the interrupted runs and run the pending ones")


class _Stop:
    """The sweep's handler of the stop signals. While runs are in flight on the local pool, each
    signal is passed on to the pool workers (as PASS_ON_SIGNAL), which pass it to their run, and
    the sweep starts no new run and waits for those to end (a second signal aborts them, as it
    aborts `sphflow run`); anywhere else the first one raises SweepInterrupted."""

    def __init__(self):
        self.signum: int | None = None
        self.workers: Callable[[], list] | None = None  # the processes to forward to

    def __call__(self, signum, frame) -> None:
        self.signum = signum
        if self.workers is None:
            raise SweepInterrupted(signum)
        for worker in self.workers():
            try:
                os.kill(worker.pid, PASS_ON_SIGNAL)
            except ProcessLookupError:  # it exited just now
                pass


@contextmanager
def _stop_on_signals() -> Iterator[_Stop]:
    stop = _Stop()
    if threading.current_thread() is not threading.main_thread():  # signals reach the main thread only
        yield stop
        return
    previous = {signum: signal.signal(signum, stop) for signum in STOP_SIGNALS}
    try:
        yield stop
    finally:
        for signum, handler in previous.items():
            signal.signal(signum, handler)


def run_sweep(sweep: Sweep, out_dir: str | Path, workers: int | None = None, scheduler: str | None = None,
              dask_local: int | None = None, timeout: float | None = None, progress: bool = False) -> Manifest:
    """Run the runs of ``sweep`` not yet finished in ``out_dir``, then write its sweep.nc.

    A run whose manifest status and dataset both say completed (or diverged: a rerun would
    only diverge again) is skipped; failed, interrupted, pending and running ones run again
    (an interrupted one resumes from its checkpoint).
    Runs go to a local pool of ``workers`` processes (default: one per core), to the Dask
    scheduler at ``scheduler``, or to a LocalCluster of ``dask_local`` workers started here.
    A run over ``timeout`` seconds is stopped and marked failed. SIGINT, SIGTERM or SIGHUP
    stops the runs in flight, records each as its dataset ends, and raises SweepInterrupted."""
    _check_options(workers, scheduler, dask_local, timeout)
    out = Path(out_dir).resolve()
    manifest = None
    with _folder_lock(out), _stop_on_signals() as stop:
        try:
            manifest = _prepare(sweep, out)
            todo = [run for run in sweep.runs if manifest.runs[run.id].status == "pending"]
            if todo:
                _warm_up(todo)
                _run_all(manifest, todo, timeout, workers, scheduler, dask_local, progress, stop)
            combine(out)
        except SweepInterrupted:  # raised by the handler outside the runs: nothing is left running
            pass
    if stop.signum is not None:
        raise SweepInterrupted(stop.signum, manifest.tally() if manifest else "")
    return manifest


def _run_all(manifest: Manifest, todo: list[Run], timeout: float | None, workers: int | None,
             scheduler: str | None, dask_local: int | None, progress: bool, stop: _Stop) -> None:
    """Run ``todo`` on the pool or Dask cluster, with the stop signals forwarded to the local pool."""
    out = manifest.path.parent
    pool_size = min(workers or os.cpu_count() or 1, len(todo))
    local = scheduler is None and dask_local is None
    with _executor(pool_size, scheduler, dask_local) as (executor, slots), _progress(len(todo), progress) as advance:
        single = min(slots, len(todo)) > 1
        jobs = [_job(out, run, timeout, single) for run in todo]
        stop.workers = multiprocessing.active_children if local else None
        try:
            _drive(manifest, jobs, executor, slots, advance, stop)
        finally:
            stop.workers = None


def _check_options(workers, scheduler, dask_local, timeout) -> None:
    if scheduler is not None and dask_local is not None:
        raise CaseError("--scheduler and --dask-local exclude each other: use one Dask cluster")
    if workers is not None and (scheduler is not None or dask_local is not None):
        raise CaseError("--workers sizes the local pool; a Dask cluster runs one run per worker thread")
    for name, value in (("--workers", workers), ("--dask-local", dask_local), ("--timeout", timeout)):
        if value is not None and value <= 0:
            raise CaseError(f"{name} must be positive (got {value})")


def _loop_key(model) -> tuple:
    """What the generated pair loop of a model depends on (codegen.LoopSpec), plus its forces."""
    return (model.scheme().loop_spec(model.dim), tuple(force.name for force in model.forces))


def _warm_up(runs: list[Run]) -> None:
    """Compile (or load) each distinct pair loop once, here, so the runs load it from numba's
    disk cache instead of compiling the same code side by side."""
    from .simulation import warm_up  # imports numba: only when runs are about to start

    models = {}
    for run in runs:
        models.setdefault(_loop_key(run.model), run.model)
    for model in models.values():
        warm_up(model)


def _job(out: Path, run: Run, timeout: float | None, single_thread: bool) -> Job:
    return Job(run.id, str(out / "cases" / f"{run.id}.yaml"), str(out / "runs"),
               str(out / "logs" / f"{run.id}.log"), timeout, single_thread)


@contextmanager
def _executor(workers: int, scheduler: str | None, dask_local: int | None) -> Iterator[tuple[Executor, int]]:
    """Where runs go and how many may run at once."""
    if scheduler is None and dask_local is None:
        # spawn: numba's threading layer and fork do not mix
        pool = ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn"),
                                   initializer=_pool_worker)
        try:
            yield pool, workers
        finally:
            pool.shutdown(wait=False, cancel_futures=True)
        return
    with _dask_client(scheduler, dask_local) as client:
        yield client.get_executor(pure=False), max(1, sum(client.nthreads().values()))


@contextmanager
def _dask_client(scheduler: str | None, dask_local: int | None):
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        raise CaseError("--scheduler and --dask-local need dask.distributed: pip install distributed") from None
    if scheduler is not None:
        try:
            client = Client(scheduler)
        except OSError as exc:
            raise CaseError(f"--scheduler {scheduler}: cannot connect ({exc})") from None
        with client:
            yield client
        return
    with LocalCluster(n_workers=dask_local, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address=None) as cluster, Client(cluster) as client:
        yield client


@contextmanager
def _progress(total: int, enabled: bool) -> Iterator[Callable[[str], None]]:
    """Yields ``advance(status)``; with ``enabled``, a bar of runs done, their outcomes and
    an ETA on stderr."""
    if not enabled:
        yield lambda status: None
        return
    bar = Progress(TextColumn("sweep"), BarColumn(), MofNCompleteColumn(), TextColumn("{task.fields[tally]}"),
                   TimeElapsedColumn(), TimeRemainingColumn(), console=Console(stderr=True))
    task = bar.add_task("sweep", total=total, tally="")
    ended: Counter = Counter()

    def advance(status: str) -> None:
        ended[status] += 1
        bar.update(task, advance=1, tally=", ".join(f"{n} {s}" for s, n in ended.items()))

    with bar:
        yield advance


def _drive(manifest: Manifest, jobs: list[Job], executor: Executor, slots: int,
           advance: Callable[[str], None], stop: _Stop) -> None:
    """Keep ``slots`` runs in flight, so a run marked running is one, and record each end; after
    a stop signal start no more and wait for those in flight."""
    queue: deque[Job] = deque(jobs)
    flying: dict = {}
    try:
        while flying or (queue and stop.signum is None):
            while queue and len(flying) < slots and stop.signum is None:
                job = queue.popleft()
                flying[executor.submit(execute, job)] = job
                manifest.update(job.run_id, status="running")
            done, _ = wait(flying, return_when=FIRST_COMPLETED)
            for future in done:
                run_id = flying.pop(future).run_id
                manifest.update(run_id, **_ended(future))
                advance(manifest.runs[run_id].status)
    finally:
        for job in flying.values():  # the sweep stopped waiting for them
            manifest.update(job.run_id, **_as_left(job))


def _as_left(job: Job) -> dict:
    """The record of a run the sweep stopped waiting for: what its dataset says if it finished,
    else interrupted (a rerun resumes it from its checkpoint)."""
    status, message = _dataset_status(job.dataset)
    if status in FINISHED:
        return {"status": status, "message": message}
    return {"status": INTERRUPTED, "message": "the sweep stopped before this run ended"}


def _ended(future) -> dict:
    try:
        return asdict(future.result())
    except Exception as exc:  # the worker itself failed: a lost Dask worker, a broken pool
        return {"status": FAILED, "message": f"worker error: {exc!r}"}


# ---------------------------------------------------------------------------------------------
# the combined dataset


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
            coords[dim_name(key)] = (axis.name, np.asarray([_label(v) for v in values]), {"sweep_key": key})
    variables = {**_recorded(records, shape, dims, aligned), **_per_run(records, shape, dims, runs)}
    attrs = {"title": "sphflow sweep", "sweep": manifest.sweep,
             "time_sampling": "union of the runs' output times; NaN where a run did not record"}
    return xr.Dataset(variables, coords, attrs)
