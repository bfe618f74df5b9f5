"""The speed/accuracy trade of a finished sweep: each run's error against the scene's reference
beside its cost, the observed convergence order per formulation, and a Pareto plot.

Errors are relative. dE_k/dt at t = 0 has an exact reference from the scene
(``reference_dEk_dt_0``): the error is P_V(0) / reference - 1 with P_V the viscous power (what
the viscous operator dissipates), and beside it the same for dEk_dt = sum m u.a (all terms).
E_k(end) is compared with the scene's reference over time where the runs recorded it (the
``reference`` diagnostic's ``kinetic_energy_exact``: an exact solution, or an independent
solver's, as the scene's ``reference_source`` says), each normalised by its own t = 0 value, so
the lattice's quadrature of E_k(0) is not counted as an error. Without one, E_k(end) is
compared with the Richardson extrapolation of the finest completed runs of the same
formulation, and the table says which runs and which order that used: that measures the runs
against their own limit, not against the equations.

Beside these the report tabulates every recorded scalar that its diagnostic marked as the error
against an independent reference (the variable attribute ``error_of``, set from
``sphflow.plugin.Variable.error_of``): its value at the sweep's last output time, its largest
|value| over time, the observed order of both, and a Pareto panel of the first. The report
names no diagnostic: what the runs recorded with the mark is what it shows.

Runs that recorded the energy budget's rates (the ``energy_rates`` diagnostic with ``energy`` and
``energy_budget``) get a section "Energy budget": each run's table of sphflow/budget.py, where
its kinetic and elastic energy went and what is left unaccounted.

A *formulation* is one point of the sweep's dimensions other than the resolution (the
dimension that carries ``discretization.resolution``, with any key zipped with it); without that
dimension each run stands alone and has no convergence order.

Where the runs recorded the gap to the scene's reference over time (``kinetic_energy_error``,
(E_k/E_k(0))_SPH / (E_k/E_k(0))_reference - 1), the report adds the *time-to-accuracy front*:
for each target of TARGETS and each formulation, the run of least particle right-hand-side
evaluations (particles x right-hand sides: a cost no machine's load changes) whose largest |gap|
over its recorded times is within the target, with its wall time; written to
``time_to_accuracy.csv`` (FRONT_COLUMNS), a table and ``time_to_accuracy.png``. Another marked
error can be the accuracy measure instead (``accuracy``, `sphflow report --accuracy NAME`): the
front is then over its largest |value| over time, and the Pareto plot gains a panel of that
largest |value| against wall time (a measure compared over part of the time only, NaN elsewhere,
has no value at the end).
"""
from __future__ import annotations

import csv
import io
import itertools
import json
import math
import textwrap
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import xarray as xr
from rich.table import Table
from scipy.optimize import brentq

from . import budget as energy
from .errors import COMPLETED, CaseError
from .atomic import write_atomic
from .sweep.combine import combine
from .sweep.manifest import Manifest

RESOLUTION_KEY = "discretization.resolution"
ASSUMED_ORDER = 2.0  # Richardson order when the three finest runs give none
RUN_COLUMNS = ("formulation", "resolution", "status", "dEk/dt(0) error, P_V", "dEk/dt(0) error, sum m u.a",
               "Ek(end) error", "Ek(end) reference", "wall (s)", "rhs evaluations", "particles")
ORDER_COLUMNS = ("formulation", "order of dEk/dt(0), P_V", "order of Ek(end)", "Ek(end) reference")
PLOTTED = {"error_viscous_power_0": "dEk/dt(0) from P_V", "error_kinetic_energy_end": "Ek(end)"}
GAP = "kinetic_energy_error"  # the reference diagnostic's (E_k/E_k(0))_SPH / (E_k/E_k(0))_reference - 1
TARGETS = (0.10, 0.05, 0.02, 0.01)  # of the largest |gap| over time, for the time-to-accuracy front
FRONT_COLUMNS = ("target", "formulation", "run", "max_abs_gap", "wall_time_s", "particle_rhs")


@dataclass
class RecordedError:
    """A recorded scalar its diagnostic marked as the error against an independent reference,
    over one formulation's runs."""

    long_name: str
    error_of: str
    end: np.ndarray  # at the sweep's last output time
    largest: np.ndarray  # largest |value| over the recorded times


@dataclass
class Formulation:
    """The runs of one formulation, by increasing resolution."""

    label: str
    resolution: np.ndarray
    status: np.ndarray
    error_viscous_power_0: np.ndarray
    error_dEk_dt_0: np.ndarray
    error_kinetic_energy_end: np.ndarray
    kinetic_energy_reference: str
    wall_time_s: np.ndarray
    rhs_evaluations: np.ndarray
    n_particles: np.ndarray
    run_id: np.ndarray  # as in the manifest: the dataset is runs/<id>.nc
    recorded: dict[str, RecordedError] = field(default_factory=dict)

    @property
    def particle_rhs(self) -> np.ndarray:
        """The machine-independent cost of each run: particles x right-hand-side evaluations."""
        return self.n_particles * self.rhs_evaluations

    def order(self, error: np.ndarray) -> float:
        """Minus the least-squares slope of log |error| against log resolution."""
        ok = np.isfinite(error) & (error != 0) & np.isfinite(self.resolution)
        if ok.sum() < 2:
            return math.nan
        return -float(np.polyfit(np.log(self.resolution[ok]), np.log(np.abs(error[ok])), 1)[0])


def observed_order(r: np.ndarray, e: np.ndarray) -> float | None:
    """Order p of e(r) = e_inf + C r^-p through three runs, None unless they converge monotonically."""
    if e[1] == e[2]:
        return None
    target = (e[0] - e[1]) / (e[1] - e[2])

    def mismatch(p):
        return (r[0] ** -p - r[1] ** -p) / (r[1] ** -p - r[2] ** -p) - target

    lo, hi = 1e-3, 20.0
    if not (np.isfinite(target) and mismatch(lo) < 0 < mismatch(hi)):
        return None
    return brentq(mismatch, lo, hi)


def richardson(r: np.ndarray, e: np.ndarray) -> tuple[float, float, bool]:
    """(e_inf, p, observed): the extrapolation of e to infinite resolution from the two finest
    runs, with p observed on the three finest when they allow it, else ASSUMED_ORDER."""
    p = observed_order(r[-3:], e[-3:]) if len(r) >= 3 else None
    observed = p is not None
    p = p if observed else ASSUMED_ORDER
    return e[-1] + (e[-1] - e[-2]) / ((r[-1] / r[-2]) ** p - 1.0), p, observed


def _kinetic_energy_reference(r, ek, ok) -> tuple[float, str]:
    r, ek = r[ok], ek[ok]
    if len(r) < 2:
        return math.nan, "none: fewer than two completed resolutions"
    value, p, observed = richardson(r, ek)
    used = ", ".join(f"{x:g}" for x in r[-3 if observed else -2:])
    return value, f"Richardson of {used}, {'observed' if observed else 'assumed'} order {p:.2f}"


def _scene_kinetic_energy_gap(sub: xr.Dataset):
    """(the gap at the end each run recorded, label), or None where no run recorded one: the
    reference diagnostic's own number, each side over its E_k(0)."""
    if GAP not in sub:
        return None
    end = sub[GAP].isel(time=-1).values
    if not np.isfinite(end).any():
        return None
    sources = [str(s) for s in np.ravel(sub.reference_source.values) if s] if "reference_source" in sub else []
    return end, (sources[0] if sources else "the scene's reference") + ", E_k(end)/E_k(0)"


def _relative(sub: xr.Dataset, name: str, reference: str) -> np.ndarray:
    if name not in sub or reference not in sub:
        return np.full(sub.status.shape, np.nan)
    return (sub[name].sel(time=0.0) / sub[reference]).values - 1.0


def _recorded_errors(sub: xr.Dataset) -> dict[str, RecordedError]:
    """The marked scalars (sweep dimensions and time only; profiles are not errors per run)."""
    out = {}
    for name, var in sub.data_vars.items():
        if var.attrs.get("error_of") and set(var.dims) == set(sub.status.dims) | {"time"}:
            values = var.transpose(*sub.status.dims, "time").values
            out[name] = RecordedError(var.attrs.get("long_name", name), var.attrs["error_of"], values[..., -1],
                                      np.fmax.reduce(np.abs(values), axis=-1))
    return out


def _resolution(ds: xr.Dataset) -> str | None:
    return next((name for name, c in ds.coords.items() if c.attrs.get("sweep_key") == RESOLUTION_KEY), None)


def summarise(ds: xr.Dataset) -> list[Formulation]:
    """The formulations of a combined sweep dataset, each with its runs' errors and costs."""
    res = _resolution(ds)
    along = ds[res].dims[0] if res else None
    others = [d for d in ds.status.dims if d != along]
    formulations = []
    for index in itertools.product(*(range(ds.sizes[d]) for d in others)):
        sub = ds.isel(dict(zip(others, index)))
        sub = sub.sortby(res) if along else sub.expand_dims("run")
        label = ", ".join(f"{name}={_readable(sub[name].item())}" for d in others for name in _keys_along(ds, d))
        formulations.append(_formulation(label or "all runs", sub, res))
    return formulations


def _keys_along(ds: xr.Dataset, dim: str) -> list[str]:
    """The swept keys' names on one sweep dimension: its grid key, or every key of its zip group."""
    return [name for name, c in ds.coords.items() if c.dims == (dim,) and "sweep_key" in c.attrs]


def _readable(value) -> str:
    """A swept value as a label reads it: a float to 6 digits (4/3 as 1.33333), a plugin choice
    {"name": "antuono", "delta": 0.1} as antuono(delta=0.1), anything else as it is."""
    if isinstance(value, float):
        return f"{value:g}"
    try:
        choice = json.loads(value) if isinstance(value, str) else None
    except ValueError:
        choice = None
    if not (isinstance(choice, dict) and "name" in choice):
        return str(value)
    options = ", ".join(f"{k}={v}" for k, v in choice.items() if k != "name")
    return f"{choice['name']}({options})" if options else str(choice["name"])


def _formulation(label: str, sub: xr.Dataset, res: str | None) -> Formulation:
    r = sub[res].values.astype(float) if res else np.full(sub.status.shape, np.nan)
    status = sub.status.values.astype(str)
    scene_gap = _scene_kinetic_energy_gap(sub)
    if scene_gap is not None:
        error_end, how = scene_gap
    else:
        ek = sub.kinetic_energy.isel(time=-1).values
        reference, how = _kinetic_energy_reference(r, ek, np.isfinite(ek) & np.isfinite(r) & (status == COMPLETED))
        error_end = ek / reference - 1.0
    return Formulation(
        label=label, resolution=r, status=status,
        error_viscous_power_0=_relative(sub, "viscous_power", "reference_dEk_dt_0"),
        error_dEk_dt_0=_relative(sub, "dEk_dt", "reference_dEk_dt_0"),
        error_kinetic_energy_end=error_end, kinetic_energy_reference=how,
        wall_time_s=sub.wall_time_s.values, rhs_evaluations=sub.rhs_evaluations.values,
        n_particles=sub.n_particles.values, run_id=sub.run_id.values.astype(str), recorded=_recorded_errors(sub),
    )


def _fmt(x: float, spec: str) -> str:
    return "—" if not np.isfinite(x) else format(x, spec)


def _run_rows(formulations: list[Formulation]) -> list[list[str]]:
    rows = []
    for f in formulations:
        for i in range(len(f.status)):
            rows.append([f.label, _fmt(f.resolution[i], "g"), str(f.status[i]),
                         _fmt(f.error_viscous_power_0[i], "+.3e"), _fmt(f.error_dEk_dt_0[i], "+.3e"),
                         _fmt(f.error_kinetic_energy_end[i], "+.3e"), f.kinetic_energy_reference,
                         _fmt(f.wall_time_s[i], ".2f"), _fmt(f.rhs_evaluations[i], ".0f"),
                         _fmt(f.n_particles[i], ".0f")])
    return rows


def _order_rows(formulations: list[Formulation]) -> list[list[str]]:
    return [[f.label, _fmt(f.order(f.error_viscous_power_0), ".2f"), _fmt(f.order(f.error_kinetic_energy_end), ".2f"),
             f.kinetic_energy_reference] for f in formulations]


def _marked(formulations: list[Formulation]) -> dict[str, RecordedError]:
    """The sweep's marked errors by name (every formulation of a sweep has the same variables)."""
    return formulations[0].recorded if formulations else {}


def _marked_tables(formulations: list[Formulation]) -> list[tuple[str, tuple[str, ...], list[list[str]]]]:
    """(title, columns, rows) of the marked errors' run table and order table; none without
    marked errors. Columns hold no "|": they go into markdown tables."""
    marked = _marked(formulations)
    if not marked:
        return []
    columns = list(itertools.chain(*((f"{name} (end)", f"{name} (max over t)") for name in marked)))
    runs = [[f.label, _fmt(f.resolution[i], "g"), str(f.status[i]),
             *(text for e in f.recorded.values() for text in (_fmt(e.end[i], "+.3e"), _fmt(e.largest[i], ".3e"))),
             _fmt(f.wall_time_s[i], ".2f")] for f in formulations for i in range(len(f.status))]
    orders = [[f.label, *(_fmt(f.order(values), ".2f") for e in f.recorded.values() for values in (e.end, e.largest))]
              for f in formulations]
    return [("errors the runs recorded against independent references",
             ("formulation", "resolution", "status", *columns, "wall (s)"), runs),
            ("observed convergence order of the recorded errors",
             ("formulation", *(f"order of {c}" for c in columns)), orders)]


@dataclass(frozen=True)
class FrontRow:
    """One row of time_to_accuracy.csv: a formulation's cheapest run within a target ("" and NaN: none is)."""

    target: float
    formulation: str
    run: str
    max_abs_gap: float  # largest |gap| over the run's recorded times
    wall_time_s: float
    particle_rhs: float
    resolution: float  # of the run, for the report's table


def cheapest_within(f: Formulation, target: float, accuracy: str = GAP) -> FrontRow:
    """The completed run of ``f`` of least particle_rhs (then least gap) whose largest |gap| (of
    the marked error ``accuracy``) is at most ``target``."""
    gaps = f.recorded[accuracy].largest
    meets = np.flatnonzero((f.status == COMPLETED) & (gaps <= target) & np.isfinite(f.particle_rhs))
    if not len(meets):
        return FrontRow(target, f.label, "", math.nan, math.nan, math.nan, math.nan)
    i = min(meets, key=lambda j: (f.particle_rhs[j], gaps[j]))
    return FrontRow(target, f.label, str(f.run_id[i]), float(gaps[i]), float(f.wall_time_s[i]),
                    float(f.particle_rhs[i]), float(f.resolution[i]))


def time_to_accuracy(formulations: list[Formulation], targets=TARGETS, accuracy: str = GAP) -> list[FrontRow]:
    """One row per target and formulation, by target; none where the runs recorded no ``accuracy``."""
    if accuracy not in _marked(formulations):
        return []
    return [cheapest_within(f, target, accuracy) for target in targets for f in formulations]


def _accuracy_of(formulations: list[Formulation], accuracy: str | None) -> str:
    """The marked error the front is over: ``accuracy`` when named (refused unless the runs
    recorded it as a marked error), else the scene's gap."""
    marked = _marked(formulations)
    if accuracy is not None and accuracy not in marked:
        raise CaseError(f"--accuracy {accuracy}: the runs recorded no error of that name against an independent "
                        f"reference; they recorded: {', '.join(marked) or 'none'}")
    return accuracy or GAP


def front_csv(rows: list[FrontRow]) -> str:
    """time_to_accuracy.csv: FRONT_COLUMNS, numbers to every digit (NaN as nan)."""
    text = io.StringIO()
    writer = csv.writer(text, lineterminator="\n")
    writer.writerow(FRONT_COLUMNS)
    for r in rows:
        cost = str(int(r.particle_rhs)) if np.isfinite(r.particle_rhs) else "nan"
        writer.writerow([f"{r.target:g}", r.formulation, r.run, repr(r.max_abs_gap), repr(r.wall_time_s), cost])
    return text.getvalue()


FRONT_TABLE = ("target", "formulation", "run", "resolution", "max abs gap", "wall (s)", "particle rhs")


def _front_rows(rows: list[FrontRow]) -> list[list[str]]:
    return [[f"{r.target:.0%}", r.formulation, r.run or "none within it", _fmt(r.resolution, "g"),
             _fmt(100 * r.max_abs_gap, ".2f") + "%" * bool(r.run), _fmt(r.wall_time_s, ".2f"),
             _fmt(r.particle_rhs, ".3e")] for r in rows]


def reference_line(dataset: str | Path) -> str | None:
    """The line `sphflow run` ends with for a run that recorded the gap to its scene's reference:
    its E_k/E_k0 at the last frame beside the reference's and the gap (the recorded one); None
    without a finite one."""
    with xr.open_dataset(dataset) as ds:
        if GAP not in ds or "kinetic_energy_exact" not in ds or not np.isfinite(ds[GAP][-1]):
            return None
        gap, exact = float(ds[GAP][-1]), float(ds.kinetic_energy_exact[-1] / ds.kinetic_energy_exact[0])
        return f"E_k/E_k0 at t = {float(ds.time[-1]):g}: {exact * (1 + gap):.4f} (reference {exact:.4f}, gap {100 * gap:+.1f}%)"


def _load(out: Path) -> tuple[list[Formulation], str]:
    path = out / "sweep.nc"
    if not path.exists():
        combine(out)
    rebuild = f"delete it and run `sphflow report {out}` again to combine it anew"
    try:
        with xr.open_dataset(path) as ds:
            ds = ds.load()
    except (OSError, ValueError) as exc:
        raise CaseError(f"{path}: not a readable sweep dataset ({exc}); {rebuild}") from None
    if ds.attrs.get("runs_fingerprint") != Manifest.load(out).fingerprint():
        raise CaseError(f"{path}: combined from other runs than {out / 'manifest.json'} lists now (runs ran again "
                        f"or changed since); {rebuild}")
    if ds.sizes["time"] == 0:
        raise CaseError(f"{out}: no run of this sweep has a dataset yet")
    return summarise(ds), ds.attrs.get("sweep", str(out))


def report_tables(out_dir: str | Path, accuracy: str | None = None) -> list[Table]:
    """The report's run table and convergence table, for a terminal."""
    formulations, sweep = _load(Path(out_dir))
    front = time_to_accuracy(formulations, accuracy=_accuracy_of(formulations, accuracy))
    tables = [(f"{sweep}: error against the reference beside cost", RUN_COLUMNS, _run_rows(formulations)),
              ("observed convergence order: minus the log-log slope of |error| vs resolution", ORDER_COLUMNS,
               _order_rows(formulations)), *_marked_tables(formulations),
              *([("time to accuracy: the cheapest run within each target of max |gap|", FRONT_TABLE,
                  _front_rows(front))] if front else [])]
    out = []
    for title, columns, rows in tables:
        out.append(Table(*columns, title=title))
        for row in rows:
            out[-1].add_row(*row)
    return out


def _markdown_table(columns, rows) -> str:
    lines = ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]
    return "\n".join(lines + ["| " + " | ".join(row) + " |" for row in rows])


def _marked_markdown(formulations: list[Formulation]) -> list[str]:
    tables = _marked_tables(formulations)
    if not tables:
        return []
    (_, run_columns, runs), (_, order_columns, orders) = tables
    return [
        "## Errors recorded against independent references",
        "Each variable its diagnostic marked as the error against an independent reference: its value at the "
        "sweep's last output time (end) and its largest |value| over the recorded times (max over t).",
        "\n".join(f"- `{name}`: {e.long_name}; against {e.error_of}" for name, e in _marked(formulations).items()),
        _markdown_table(run_columns, runs),
        "### Observed convergence order of the recorded errors",
        "Minus the least-squares slope of log |error| against log resolution.",
        _markdown_table(order_columns, orders),
    ]


def _front_markdown(front: list[FrontRow], formulations: list[Formulation], accuracy: str = GAP) -> list[str]:
    if not front:
        return []
    gap = ("gap = (E_k/E_k(0))_SPH / (E_k/E_k(0))_reference - 1 (the runs' `kinetic_energy_error`)" if accuracy == GAP
           else f"gap = `{accuracy}`: {_marked(formulations)[accuracy].long_name}")
    return ["## Time to accuracy",
            "For each target and formulation, the cheapest completed run whose largest |gap| over its recorded "
            f"times is within the target, {gap}. Cheapest by particle right-hand sides (particles x right-hand-side "
            "evaluations: the same on any machine); its wall time beside it. `time_to_accuracy.csv` holds the same "
            "rows to every digit.",
            _markdown_table(FRONT_TABLE, _front_rows(front)),
            "![cost against the largest gap, each formulation's front](time_to_accuracy.png)"]


def budgets(out: Path) -> list[tuple[str, energy.Budget]]:
    """(run label, energy budget) of each completed run of the sweep that recorded the rates."""
    found = []
    for record in Manifest.load(out).runs.values():
        path = out / "runs" / f"{record.id}.nc"
        if record.status != COMPLETED or not path.exists():
            continue
        with xr.open_dataset(path) as ds:
            if all(name in ds for name in energy.NEEDED):
                label = ", ".join(f"{key} = {value}" for key, value in record.values.items()) or record.id
                found.append((f"{label} (run {record.id})", energy.budget(ds.load())))
    return found


def _budget_markdown(found: list[tuple[str, energy.Budget]]) -> list[str]:
    if not found:
        return []
    return ["## Energy budget",
            "Where each run's kinetic and elastic energy went from its first to its last frame: the change of each "
            "energy against the time integrals, over every step, of the terms d(E_k + E_el)/dt is made of "
            "(fluid-fluid pressure power and elastic rate cancel pair by pair). The residual is what the time "
            "integration leaves unaccounted; beside it the trapezoid over the frames alone and Richardson's "
            "estimate of its error.",
            *(energy.markdown(b, label) for label, b in found)]


def _markdown(formulations: list[Formulation], sweep: str, found: list[tuple[str, energy.Budget]] = (),
              front: list[FrontRow] = (), accuracy: str = GAP) -> str:
    return "\n\n".join([
        f"# Speed and accuracy of `{sweep}`",
        "Errors are relative. dEk/dt(0): P_V(0) / reference_dEk_dt_0 - 1 (P_V the viscous power) and "
        "dEk_dt(0) / reference_dEk_dt_0 - 1, against the scene's exact value. Ek(end): against the scene's "
        "reference over time (exact or an independent solver's, each side normalised by its E_k(0)) where the runs "
        "recorded it, else against the Richardson extrapolation of the finest completed runs of the same "
        "formulation (the runs' own limit, not the equations'), as the reference column says. Wall time is the run's own, without process start-up.",
        "## Runs", _markdown_table(RUN_COLUMNS, _run_rows(formulations)),
        "## Observed convergence order", "Minus the least-squares slope of log |error| against log resolution.",
        _markdown_table(ORDER_COLUMNS, _order_rows(formulations)),
        *_marked_markdown(formulations),
        "## Error against wall time", "Completed runs only (a run that stopped early has the wall time of part of it).",
        "![error against wall time, with the Pareto front](pareto.png)",
        *_front_markdown(list(front), formulations, accuracy),
        *_budget_markdown(list(found)),
    ]) + "\n"


def pareto_front(cost: np.ndarray, error: np.ndarray) -> np.ndarray:
    """Indices of the runs no other run beats on both cost and error, by increasing cost."""
    front, best = [], math.inf
    for i in np.argsort(cost, kind="stable"):
        if error[i] < best:
            front.append(i)
            best = error[i]
    return np.array(front, dtype=int)


def _panels(formulations: list[Formulation], accuracy: str | None = None) -> list[tuple[str, str, list[np.ndarray]]]:
    """(title, y label, error per formulation) of each Pareto panel: the report's own errors,
    then the marked ones at the end, then the named ``accuracy``'s largest |value| over time. A
    panel without a finite error is left out (when none has one, the report's own stay, empty)."""
    own = [(title, f"|relative error of {title}|", [getattr(f, attr) for f in formulations])
           for attr, title in PLOTTED.items()]
    marked = [(f"{name} (end)", f"|{name}| at the end", [f.recorded[name].end for f in formulations])
              for name in _marked(formulations)]
    largest = [(f"{accuracy} (max over t)", f"largest |{accuracy}| over time",
                [f.recorded[accuracy].largest for f in formulations])] if accuracy else []
    panels = [panel for panel in own + marked + largest if any(np.isfinite(error).any() for error in panel[2])]
    return panels or own


def plotted(f: Formulation, error: np.ndarray) -> np.ndarray:
    """Which runs of ``f`` a Pareto panel shows: the completed ones with a finite, non-zero error
    and wall time. A run that diverged or failed stopped early: its wall time is that of part
    of the run and its error over part of the time, so it would sit on the front unearned."""
    error = np.abs(error)
    return (f.status == COMPLETED) & np.isfinite(error) & (error > 0) & np.isfinite(f.wall_time_s)


def _figure(columns: int = 1, rows: int = 1, size=(5.5, 4.5)):
    """A matplotlib Figure on the Agg canvas (no pyplot state) and its axes, flat."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(size[0] * columns, size[1] * rows), layout="constrained")
    FigureCanvasAgg(fig)
    return fig, fig.subplots(rows, columns, sharex=True, squeeze=False).ravel()


def _save(fig, path: Path) -> None:
    png = io.BytesIO()
    fig.savefig(png, format="png", dpi=120)
    write_atomic(path, png.getvalue())


def _plot(formulations: list[Formulation], path: Path, accuracy: str | None = None) -> None:
    panels = _panels(formulations, accuracy)
    columns = len(panels) if len(panels) <= 3 else math.ceil(len(panels) / 2)
    fig, axes = _figure(columns, math.ceil(len(panels) / columns))
    for ax in axes[len(panels):]:
        fig.delaxes(ax)
    for ax, (title, ylabel, errors_of) in zip(axes, panels):
        costs, errors = [], []
        for f, error in zip(formulations, errors_of):
            error, ok = np.abs(error), plotted(f, error)
            ax.loglog(f.wall_time_s[ok], error[ok], "o", label=f.label)
            _annotate_resolutions(ax, f.wall_time_s[ok], error[ok], f.resolution[ok])
            costs.extend(f.wall_time_s[ok])
            errors.extend(error[ok])
        front = pareto_front(np.array(costs), np.array(errors))
        if len(front):
            ax.step(np.array(costs)[front], np.array(errors)[front], "k--", where="post", lw=1, label="Pareto front")
        ax.set(xlabel="wall time (s)", ylabel=ylabel, title=title)
        ax.legend(fontsize="small")
    _save(fig, path)


def _annotate_resolutions(ax, x, y, resolution) -> None:
    for xi, yi, r in zip(x, y, resolution):
        ax.annotate(_fmt(r, "g"), (xi, yi), textcoords="offset points", xytext=(4, 4), fontsize="x-small")


def _plot_front(formulations: list[Formulation], path: Path, accuracy: str = GAP) -> None:
    """Particle right-hand sides against the largest |gap|, log-log: each formulation's completed
    runs (labelled by resolution) and its front, the least cost that reaches a given gap, as a
    step line; the targets as dotted lines."""
    fig, (ax,) = _figure(size=(7.0, 5.0 + 0.3 * len(formulations)))
    for f in formulations:
        gap, cost = f.recorded[accuracy].largest, f.particle_rhs
        ok = (f.status == COMPLETED) & np.isfinite(gap) & (gap > 0) & np.isfinite(cost)
        (points,) = ax.loglog(gap[ok], cost[ok], "o", label=textwrap.fill(f.label, 100))
        _annotate_resolutions(ax, gap[ok], cost[ok], f.resolution[ok])
        front = pareto_front(cost[ok], gap[ok])[::-1]  # by increasing gap
        if len(front):
            ax.step(gap[ok][front], cost[ok][front], "--", where="post", lw=1, color=points.get_color())
    for target in TARGETS:
        ax.axvline(target, color="0.6", ls=":", lw=1)
        ax.annotate(f"{target:.0%}", (target, 1.0), xycoords=("data", "axes fraction"), xytext=(2, -10),
                    textcoords="offset points", fontsize="x-small", color="0.4")
    gap = "gap = (E_k/E_k0)_SPH / (E_k/E_k0)_reference - 1" if accuracy == GAP else f"gap = {accuracy}"
    ax.set(xlabel=f"largest |gap| over time, {gap}",
           ylabel="particle right-hand sides", title="time to accuracy: each run's cost, each formulation's front")
    fig.legend(loc="outside lower center", fontsize="x-small")  # below the axes: labels are long
    _save(fig, path)


def make_report(out_dir: str | Path, accuracy: str | None = None) -> list[Path]:
    """Write DIR/report.md and DIR/pareto.png for a finished sweep, and, where the runs recorded
    the gap to the scene's reference (or the marked error named ``accuracy``),
    DIR/time_to_accuracy.csv and .png; returns their paths."""
    out = Path(out_dir)
    formulations, sweep = _load(out)
    measure = _accuracy_of(formulations, accuracy)
    front = time_to_accuracy(formulations, accuracy=measure)
    paths = [out / "report.md", out / "pareto.png"]
    write_atomic(paths[0], _markdown(formulations, sweep, budgets(out), front, measure))
    _plot(formulations, paths[1], accuracy)
    if front:
        paths += [out / "time_to_accuracy.csv", out / "time_to_accuracy.png"]
        write_atomic(paths[2], front_csv(front))
        _plot_front(formulations, paths[3], measure)
    return paths
