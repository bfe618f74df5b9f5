"""Typer commands of the job runner: ``sphflow sweep``, ``sphflow status``, ``sphflow report``.

Registered in :mod:`sphflow.cli.app` with ``app.command()(...)``. The sweep and the report are
imported inside the commands, so other commands do not pay for xarray and matplotlib.
"""
from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer
from rich.markup import escape
from rich.table import Table
from rich.text import Text

from .console import bad_input, err, fail, out, output_failed
from ..errors import (COMPLETED, DIVERGED, FAILED, INTERRUPTED, INTERRUPTED_EXIT, IO_FAILED, PENDING, RUNNING,
                      CaseError, sweep_exit_code)

# Above either, `sphflow sweep` asks for --yes. At the ~1.2e5 particle-steps/s one core does
# under load (docs/performance.md), 1e10 particle-steps are a day of one core; and every run is
# a `sphflow run` process of its own, 2-4 s of start-up, so 1,000 runs are an hour of start-up
# alone on 2 cores. The largest sweep cases/sweeps ships (stretch_320: 2 runs, 5e9) is below both.
CONFIRM_RUNS = 1000
CONFIRM_PARTICLE_STEPS = 1e10


STYLE = {PENDING: "dim", RUNNING: "cyan", COMPLETED: "green", FAILED: "red", DIVERGED: "yellow",
         INTERRUPTED: "magenta", IO_FAILED: "red"}  # of each status in `sphflow status`


def sweep(
    sweep_file: Path = typer.Argument(..., help="sweep YAML file (base, set, grid, zip)"),
    out_dir: Optional[Path] = typer.Option(None, "--out", help="sweep folder [default: sweeps/<sweep file stem>]"),
    workers: Optional[int] = typer.Option(None, "--workers", help="local pool size [default: one per core]"),
    scheduler: Optional[str] = typer.Option(None, "--scheduler", help="run on the Dask scheduler at ADDRESS"),
    dask_local: Optional[int] = typer.Option(None, "--dask-local", help="run on a Dask LocalCluster of N workers"),
    timeout: Optional[float] = typer.Option(None, "--timeout", help="seconds a run may take before it is failed"),
    yes: bool = typer.Option(False, "--yes", help=f"start a sweep of more than {CONFIRM_RUNS} runs or "
                                                  f"{CONFIRM_PARTICLE_STEPS:.0e} particle-steps"),
):
    """Run every case of a sweep file and combine them into OUT/sweep.nc.

    Prints the plan first (runs, particle-steps, memory a run); a sweep above the size --yes
    names is refused without it. Running the same sweep again skips the runs that completed,
    resumes the interrupted ones and reruns the others. SIGINT (Ctrl-C), SIGTERM or SIGHUP
    stops the running runs, which keep their datasets and checkpoints.
    Exit status: 0 all runs completed, 3 some diverged, 4 some could not write their output
    (or the sweep its own), 1 some failed, 2 bad input, 130 interrupted."""
    from ..sweep.executors import SweepInterrupted, run_sweep
    from ..sweep.spec import load_sweep, plan

    with bad_input():
        runs = load_sweep(sweep_file, max_runs=None if yes else CONFIRM_RUNS)
        cost = plan(runs)
        if cost.particle_steps > CONFIRM_PARTICLE_STEPS and not yes:
            fail(f"{sweep_file}: {cost}: more than {CONFIRM_PARTICLE_STEPS:.0e} particle-steps, about a day of one "
                 "core; check the grid, then give --yes to start it")
        err.print(f"plan: {cost}", highlight=False, soft_wrap=True)
        try:
            manifest = run_sweep(runs, out_dir or Path("sweeps") / sweep_file.stem, workers=workers,
                                 scheduler=scheduler, dask_local=dask_local, timeout=timeout, progress=err.is_terminal)
        except OSError as exc:  # the manifest or sweep.nc: a full disk
            output_failed(exc)
        except SweepInterrupted as exc:
            err.print(f"[magenta]interrupted:[/] {escape(str(exc))}", highlight=False, soft_wrap=True)
            raise typer.Exit(INTERRUPTED_EXIT) from None
    err.print(manifest.tally())
    print(manifest.path.with_name("sweep.nc"))
    raise typer.Exit(sweep_exit_code({run.status for run in manifest.runs.values()}))


def status(target: Path = typer.Argument(..., help="sweep folder, or a run's dataset (.nc, .nc.part) or progress file")):
    """Where things stand: a sweep folder's manifest (each run's grid values, status, wall time and
    log), or one run's progress from OUT/<name>.progress.json (status, t of t_end, step, frames)."""
    with bad_input():
        if target.is_dir():
            out.print(status_table(target))
        else:
            out.print(_run_status(target), highlight=False, soft_wrap=True)


def status_table(out_dir: Path) -> Table:
    """The manifest of a sweep folder as a table: one row per run."""
    from ..sweep.manifest import Manifest
    from ..sweep.spec import label

    manifest = Manifest.load(Path(out_dir))
    keys = [key for axis in manifest.axes for key in axis]
    table = Table("run", *keys, "status", "wall (s)", "message", "log", title=f"{manifest.sweep}: {manifest.tally()}")
    for r in manifest.runs.values():
        wall = f"{r.wall_time_s:.1f}" if r.wall_time_s is not None else ""
        table.add_row(r.id, *(str(label(r.values[key])) for key in keys), Text(r.status, STYLE[r.status]),
                      wall, Text(r.message), r.log)
    return table


def _run_status(target: Path) -> str:
    """One line on the run of a dataset or progress file (CaseError if there is none to read)."""
    from ..run.progress import SUFFIX, describe, progress_path, read_progress, writer_alive

    if target.name.endswith(SUFFIX):
        path = target
    elif target.name.endswith((".nc", ".nc.part")):
        path = progress_path(target)
    else:
        raise CaseError(f"{target}: not a sweep folder, a run's dataset (.nc, .nc.part) or its progress file "
                        f"(*{SUFFIX})")
    if not path.exists():
        raise CaseError(f"{target}: no progress file {path} (no run was started there, or by an older sphflow)")
    try:
        record = read_progress(path)
    except ValueError as exc:
        raise CaseError(str(exc)) from None
    return describe(record, writer_alive(Path(record.get("dataset", path))))


def report(sweep_dir: Path = typer.Argument(..., help="sweep folder"),
           accuracy: Optional[str] = typer.Option(
               None, "--accuracy", help="a recorded error against an independent reference (e.g. surge_front_error) "
                                        "as the accuracy measure: its largest |value| over time for the "
                                        "time-to-accuracy front and a Pareto panel [default: kinetic_energy_error]")):
    """Error against the scene's reference beside cost, convergence orders and the Pareto plot.

    Writes DIR/report.md and DIR/pareto.png, and where the runs recorded a gap to the reference
    (or the --accuracy error) DIR/time_to_accuracy.csv and .png (the cheapest run per formulation
    within 10/5/2/1%); prints the tables."""
    from ..sweep.report import make_report, report_tables

    with bad_input():
        paths = make_report(sweep_dir, accuracy)
        for table in report_tables(sweep_dir, accuracy):
            out.print(table)
    for path in paths:
        print(path)
