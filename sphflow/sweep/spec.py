"""The sweep file: a base case, overrides for every run (``set``), a cartesian ``grid`` and ``zip``
groups whose lists vary together; every run resolved, validated, composed and named.

:func:`load_sweep` checks every run's full case before anything runs. A run is named by a hash of
its resolved case (:func:`run_id`), so the same case always maps to the same files and running a
sweep again finds what is done. :func:`plan` is what the sweep will cost.
"""
from __future__ import annotations

import copy
import difflib
import hashlib
import itertools
import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml
from pydantic import BaseModel, ConfigDict

from ..model.compose import Model, compose
from ..case.schema import Case
from ..case.load import case_from_dict
from ..case.reading import read_yaml
from ..case.overrides import set_path
from ..errors import CaseError


SWEEP_KEYS = ("base", "set", "grid", "zip")
COSTS = {"wall_time_s": "s", "rhs_evaluations": "1", "n_particles": "1"}
RESERVED = {"time", "status", "run_id", *COSTS}  # names sweep.nc uses for itself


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


class SweepFile(BaseModel):
    """What a sweep file says, beside the case model it starts from (:class:`sphflow.case.schema.Case`):
    the base case file, the overrides of every run (``set``) and the axes (each ``grid`` key, each
    ``zip`` group). :meth:`read` checks the file so that every message names it and the key, as
    the case's own messages do."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    path: Path
    base: Path  # the case file, resolved against the sweep file's folder
    overrides: dict[str, Any]
    axes: list[Axis]

    @classmethod
    def read(cls, path: Path) -> SweepFile:
        data = _sweep_mapping(path)
        overrides = _mapping(path, "set", data.get("set") or {})
        axes = _axes(path, data)
        _check_names(path, overrides, axes)
        return cls(path=path, base=_base_file(path, data["base"]), overrides=overrides, axes=axes)

    @property
    def size(self) -> int:
        """How many runs the grid holds."""
        return math.prod(len(axis) for axis in self.axes)

    def base_case(self) -> dict:
        """The base case file's mapping, before any override."""
        try:
            data, _ = read_yaml(self.base)
        except CaseError as exc:
            raise CaseError(f"{self.path}: key 'base': {exc}") from None
        if not isinstance(data, dict):
            raise CaseError(f"{self.base}: a case file is a YAML mapping with keys {', '.join(Case.model_fields)}")
        if "base" in data and set(data) <= set(SWEEP_KEYS):
            raise CaseError(f"{self.path}: key 'base': {self.base} is a sweep file, not a case file; name the case "
                            f"file it starts from (its own base: {data['base']})")
        return data

    def runs(self) -> list[Run]:
        """Every run, resolved, composed and named, in grid order (the last axis fastest)."""
        base = self.base_case()
        return [_run(self.path, base, self.overrides, self.axes, index)
                for index in itertools.product(*(range(len(axis)) for axis in self.axes))]


def load_sweep(path: str | Path, max_runs: int | None = None) -> Sweep:
    """Read a sweep file and resolve, validate and name every run; raises CaseError.

    Every run's case is checked (and composed) here, so a bad value is refused before the
    first run starts rather than after hours of the others. A grid of more than ``max_runs``
    runs is refused before that (composing 10,000 runs takes minutes)."""
    path = Path(path)
    spec = SweepFile.read(path)
    if max_runs is not None and spec.size > max_runs:
        raise CaseError(f"{path}: the grid has {spec.size} runs, more than {max_runs}, each a `sphflow run` process "
                        "of its own; check the grid, then give --yes to start them all")
    runs = spec.runs()
    _check_distinct(path, runs)
    return Sweep(path, spec.axes, runs)


def _sweep_mapping(path: Path) -> dict:
    data, _ = read_yaml(path)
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


def label(value) -> Any:
    """A grid value as a coordinate value: scalars as they are, anything else as flow YAML (JSON)."""
    return value if isinstance(value, (bool, int, float, str)) else json.dumps(value)


def _describe(values: dict) -> str:
    return ", ".join(f"{key} = {label(value)}" for key, value in values.items())


def _run(path: Path, base_data: dict, overrides: dict, axes: list[Axis], index: tuple[int, ...]) -> Run:
    values = {key: value for axis, i in zip(axes, index) for key, value in axis.point(i).items()}
    where = f"{path} [{_describe(values)}]" if values else str(path)
    data = copy.deepcopy(base_data)
    for key, value in {**overrides, **values}.items():
        try:
            set_path(data, key.split("."), value)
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
        set_path(data, key.split("."), {"name": choice.name, **options})
    return hashlib.sha256(yaml.safe_dump(data, sort_keys=True).encode()).hexdigest()[:12]


def _check_distinct(path: Path, runs: list[Run]) -> None:
    seen: dict[str, Run] = {}
    for run in runs:
        if run.id in seen:
            raise CaseError(f"{path}: [{_describe(seen[run.id].values)}] and [{_describe(run.values)}] "
                            "resolve to the same case")
        seen[run.id] = run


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
