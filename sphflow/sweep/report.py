"""The report of a finished sweep (``sphflow report``): report.md, its terminal tables and
time_to_accuracy.csv, from the numbers of :mod:`sphflow.sweep.summary` and the figures of
:mod:`sphflow.sweep.figures`: each run's error against the scene's reference beside its cost,
the observed convergence order per formulation, and a Pareto plot.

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
``energy_budget``) get a section "Energy budget": each run's table of sphflow/energy/budget.py, where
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
has no value at the end). Runs that stopped early (diverged, failed) are left off the plots.
"""
from __future__ import annotations

import csv
import io
import itertools
from pathlib import Path

import numpy as np
import xarray as xr
from rich.table import Table

from ..energy import budget as energy
from ..errors import COMPLETED, CaseError
from ..io.atomic import write_atomic
from .combine import combine
from .figures import plot_front, plot_pareto
from .manifest import Manifest
from .summary import GAP, Formulation, FrontRow, accuracy_of, fmt, marked_errors, summarise, time_to_accuracy

RUN_COLUMNS = ("formulation", "resolution", "status", "dEk/dt(0) error, P_V", "dEk/dt(0) error, sum m u.a",
               "Ek(end) error", "Ek(end) reference", "wall (s)", "rhs evaluations", "particles")
ORDER_COLUMNS = ("formulation", "order of dEk/dt(0), P_V", "order of Ek(end)", "Ek(end) reference")
FRONT_COLUMNS = ("target", "formulation", "run", "max_abs_gap", "wall_time_s", "particle_rhs")


def _run_rows(formulations: list[Formulation]) -> list[list[str]]:
    rows = []
    for f in formulations:
        for i in range(len(f.status)):
            rows.append([f.label, fmt(f.resolution[i], "g"), str(f.status[i]),
                         fmt(f.error_viscous_power_0[i], "+.3e"), fmt(f.error_dEk_dt_0[i], "+.3e"),
                         fmt(f.error_kinetic_energy_end[i], "+.3e"), f.kinetic_energy_reference,
                         fmt(f.wall_time_s[i], ".2f"), fmt(f.rhs_evaluations[i], ".0f"),
                         fmt(f.n_particles[i], ".0f")])
    return rows


def _order_rows(formulations: list[Formulation]) -> list[list[str]]:
    return [[f.label, fmt(f.order(f.error_viscous_power_0), ".2f"), fmt(f.order(f.error_kinetic_energy_end), ".2f"),
             f.kinetic_energy_reference] for f in formulations]


def _marked_tables(formulations: list[Formulation]) -> list[tuple[str, tuple[str, ...], list[list[str]]]]:
    """(title, columns, rows) of the marked errors' run table and order table; none without
    marked errors. Columns hold no "|": they go into markdown tables."""
    marked = marked_errors(formulations)
    if not marked:
        return []
    columns = list(itertools.chain(*((f"{name} (end)", f"{name} (max over t)") for name in marked)))
    runs = [[f.label, fmt(f.resolution[i], "g"), str(f.status[i]),
             *(text for e in f.recorded.values() for text in (fmt(e.end[i], "+.3e"), fmt(e.largest[i], ".3e"))),
             fmt(f.wall_time_s[i], ".2f")] for f in formulations for i in range(len(f.status))]
    orders = [[f.label, *(fmt(f.order(values), ".2f") for e in f.recorded.values() for values in (e.end, e.largest))]
              for f in formulations]
    return [("errors the runs recorded against independent references",
             ("formulation", "resolution", "status", *columns, "wall (s)"), runs),
            ("observed convergence order of the recorded errors",
             ("formulation", *(f"order of {c}" for c in columns)), orders)]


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
    return [[f"{r.target:.0%}", r.formulation, r.run or "none within it", fmt(r.resolution, "g"),
             fmt(100 * r.max_abs_gap, ".2f") + "%" * bool(r.run), fmt(r.wall_time_s, ".2f"),
             fmt(r.particle_rhs, ".3e")] for r in rows]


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
    front = time_to_accuracy(formulations, accuracy=accuracy_of(formulations, accuracy))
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
        "\n".join(f"- `{name}`: {e.long_name}; against {e.error_of}" for name, e in marked_errors(formulations).items()),
        _markdown_table(run_columns, runs),
        "### Observed convergence order of the recorded errors",
        "Minus the least-squares slope of log |error| against log resolution.",
        _markdown_table(order_columns, orders),
    ]


def _front_markdown(front: list[FrontRow], formulations: list[Formulation], accuracy: str = GAP) -> list[str]:
    if not front:
        return []
    gap = ("gap = (E_k/E_k(0))_SPH / (E_k/E_k(0))_reference - 1 (the runs' `kinetic_energy_error`)" if accuracy == GAP
           else f"gap = `{accuracy}`: {marked_errors(formulations)[accuracy].long_name}")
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


def make_report(out_dir: str | Path, accuracy: str | None = None) -> list[Path]:
    """Write DIR/report.md and DIR/pareto.png for a finished sweep, and, where the runs recorded
    the gap to the scene's reference (or the marked error named ``accuracy``),
    DIR/time_to_accuracy.csv and .png; returns their paths."""
    out = Path(out_dir)
    formulations, sweep = _load(out)
    measure = accuracy_of(formulations, accuracy)
    front = time_to_accuracy(formulations, accuracy=measure)
    paths = [out / "report.md", out / "pareto.png"]
    write_atomic(paths[0], _markdown(formulations, sweep, budgets(out), front, measure))
    plot_pareto(formulations, paths[1], accuracy)
    if front:
        paths += [out / "time_to_accuracy.csv", out / "time_to_accuracy.png"]
        write_atomic(paths[2], front_csv(front))
        plot_front(formulations, paths[3], measure)
    return paths
