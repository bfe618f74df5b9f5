"""The ``sphflow`` command line. Exit codes: 0 completed, 1 internal error (a bug; `sweep`: some runs
failed), 2 bad input, 3 diverged, 4 output could not be written (io_error), 130 interrupted."""
from __future__ import annotations

import logging
import os
import sys
import time
from contextlib import contextmanager, nullcontext
from pathlib import Path
from typing import List, Optional

import numpy as np
import typer
from rich import box
from rich.markup import escape
from rich.table import Table

from . import analysis as cli_analysis, outputs as cli_outputs, reference as cli_reference, runner as cli_runner
from ..model import registry
from ..model.compose import Model, compose
from ..case.schema import Case
from ..case.load import load_case
from ..case.overrides import parse_overrides
from .console import bad_input, err, fail, internal_error, out
from ..errors import COMPLETED, EXIT, INTERRUPTED_EXIT, IO_ERROR, IO_FAILED, SHOW_TRACEBACK

app = typer.Typer(add_completion=False, no_args_is_help=True, pretty_exceptions_enable=False,
                  help="Plugin-based SPH for viscous free-surface flows.")
analyze_app = typer.Typer(no_args_is_help=True, help="Continuous-form analysis of the SPH operators.")
app.add_typer(analyze_app, name="analyze")
app.add_typer(cli_reference.app, name="reference")

SetOption = typer.Option(None, "--set", help="override a case key: KEY=VALUE, KEY a dotted path (repeatable)")


def _load(case_file: Path, sets: list[str] | None) -> tuple[Case, Model]:
    with bad_input():
        return _composed(case_file, sets)


def _composed(case_file: Path, sets: list[str] | None) -> tuple[Case, Model]:
    case = load_case(case_file, parse_overrides(sets or []))
    return case, compose(case)


@app.command()
def run(
    case_file: Path = typer.Argument(..., help="case YAML file"),
    sets: Optional[List[str]] = SetOption,
    out_dir: Path = typer.Option(Path("results"), "--out", help="folder for <case name>.nc"),
    resume: bool = typer.Option(False, "--resume", help="continue an interrupted run from its last checkpoint"),
    overwrite: bool = typer.Option(False, "--overwrite", help="start afresh, discarding the dataset (.part) and "
                                   "checkpoint an unfinished run left in OUT (a plain run refuses them; --resume "
                                   "goes on with them)"),
):
    """Run a case and write its dataset to OUT/<case name>.nc (and a checkpoint at every frame).

    A run that did not finish (killed, interrupted, stopped by a full disk) leaves its dataset and
    checkpoint in OUT: --resume goes on with it, --overwrite discards it; a plain run refuses it.
    A dataset already there is replaced when the run ends, only by a run that completes: one that
    does not leaves it in place and keeps its own frames in OUT/<case name>.nc.part.
    With SPHFLOW_OUTCOME set, the outcome is also written there as data (sphflow.run.outcome)."""
    from ..run.outcome import OutcomeRecorder
    from ..run.stopping import Interrupted, stop_if_asked, stop_on_signals

    with stop_on_signals() as stop:  # before the slow imports: SIGINT, SIGTERM, SIGHUP all end as interrupted
        try:
            with bad_input(), OutcomeRecorder() as outcome:  # the recorder sees a CaseError before bad_input
                from ..io.outdir import OutputFailed
                from ..run.runs import run_case  # numba and the loop load only for a real run

                case, model = _composed(case_file, sets)
                stop_if_asked(stop, "during start-up")
                options = {"resume": resume, "overwrite": overwrite, "note": _note}
                try:
                    if err.is_terminal:
                        with _progress(case.time.t_end) as on_step:
                            result = run_case(model, out_dir, on_step, stop, **options)
                    else:
                        result = run_case(model, out_dir, should_stop=stop, **options)
                except OutputFailed as exc:  # before any work: no room for the first frame
                    message = f"{exc}; nothing was written: free space (or give another --out), then run the same " \
                              "command again"
                    outcome.record(IO_FAILED, message)
                    err.print(f"[bold red]io_error:[/] {escape(message)}", highlight=False, soft_wrap=True)
                    raise typer.Exit(IO_ERROR) from None
                outcome.record(result.status, result.message, result.t, result.steps)
        except Interrupted as exc:
            err.print(f"[red]interrupted[/]: {exc}", soft_wrap=True)
            raise typer.Exit(INTERRUPTED_EXIT) from None
    style = "green" if result.status == COMPLETED else "red"
    err.print(f"[{style}]{result.status}[/]: {result.message}; {result.n_particles} particles, "
              f"{result.wall_time_s:.1f} s wall, {result.rhs_evaluations} right-hand sides", soft_wrap=True)
    print(result.path, flush=True)
    if result.status == COMPLETED:
        _reference_line(result.path)
    raise typer.Exit(EXIT[result.status])


def _reference_line(dataset: Path) -> None:
    """Last on stderr, where it is read first: a completed run's E_k/E_k0 beside its scene's
    reference and the gap (stdout keeps only the dataset's path, for scripts)."""
    from ..sweep.report import reference_line

    try:
        line = reference_line(dataset)
    except Exception as exc:  # the summary of a completed run never changes its exit status
        _note(f"no summary line ({exc.__class__.__name__}: {exc})")
        return
    if line is not None:
        err.print(f"[bold]{escape(line)}[/]", highlight=False, soft_wrap=True)


def _note(text: str) -> None:
    err.print(f"[yellow]note:[/] {escape(text)}", highlight=False, soft_wrap=True)


class _ShowSetUp(logging.Handler):
    """Passes the set-up stages the core logs (``sphflow.setup``) to a display."""

    def __init__(self, show):
        super().__init__(logging.INFO)
        self.show = show

    def emit(self, record: logging.LogRecord) -> None:
        self.show(record.getMessage())


@contextmanager
def _set_up_shown(show):
    """Within: each set-up stage the core logs goes to ``show`` (a big case's take seconds to minutes)."""
    logger, handler = logging.getLogger("sphflow.setup"), _ShowSetUp(show)
    logger.setLevel(logging.INFO)
    logger.addHandler(handler)
    try:
        yield
    finally:
        logger.removeHandler(handler)


class _progress:
    """Rich progress bar of simulated time, steps/s and ETA, refreshed at most 10 times a second;
    before the first step it names the set-up stage under way."""

    def __init__(self, t_end: float):
        from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

        self.t_end = t_end
        self.bar = Progress(TextColumn("t = {task.completed:.4g} / {task.total:.4g} s"), BarColumn(),
                            TextColumn("{task.fields[rate]}"), TimeRemainingColumn(), console=err)
        self.task = self.bar.add_task("run", total=t_end, rate="set-up")
        self.started = self.last = time.perf_counter()
        self.shown = _set_up_shown(lambda stage: self.bar.update(self.task, rate=f"set-up: {stage}"))

    def __enter__(self):
        self.bar.start()
        self.shown.__enter__()

        def on_step(t: float, steps: int) -> None:
            now = time.perf_counter()
            if now - self.last > 0.1:
                self.last = now
                self.bar.update(self.task, completed=t, rate=f"{steps / (now - self.started):.1f} steps/s")

        return on_step

    def __exit__(self, *exc):
        self.shown.__exit__(*exc)
        self.bar.stop()


@app.command()
def validate(case_file: Path = typer.Argument(..., help="case YAML file"), sets: Optional[List[str]] = SetOption):
    """Check a case and print the model it composes."""
    case, model = _load(case_file, sets)
    with err.status(f"building the particles ({model.n_particles})") if err.is_terminal else nullcontext():
        init = model.scene.build(case.scene.opts, model.scene_context)
    vmax = float(np.sqrt((init.v**2).sum(axis=1).max())) if len(init.v) else 0.0
    g = np.zeros_like(init.x)
    for force, prm in model.scheme().forces:
        force.add(init.x, 0.0, prm, g)
    gmax = float(np.sqrt((g**2).sum(axis=1).max())) if len(g) else 0.0
    limits = model.dt_limits(vmax, gmax)
    binding = min(limits, key=limits.get)

    table = Table(title=f"case '{case.name}' ({case_file})", show_header=False)
    for key, kind, choice in case.plugin_choices():
        i = registry.info(kind, choice.name)
        table.add_row(key, f"{choice.name}  [dim]({i.distribution} {i.version})[/]")
    for term, runs, why in model.terms():
        table.add_row(f"term: {term}", ("[green]runs[/]" if runs else "[yellow]left out[/]") + f"  {why}")
    walls = "".join(f", and {len(s.m)} in wall '{name}'" for name, s in init.walls.items())
    table.add_row("particles", f"{len(init.x)} in {model.dim}D{walls}, dx = {model.dx:.4g}, h = {model.h:.4g}")
    for name, value in limits.items():
        table.add_row(f"dt limit: {name}", f"{value:.4g} s" + ("  [bold](binds)[/]" if name == binding else ""))
    euler = model.viscous_step()
    if euler is not None and "viscous" not in limits:  # a super-stepping integrator lifted it
        table.add_row("viscous step", f"super-stepped ({model.integrator.name}): dt = {limits[binding] / euler:.3g} x "
                                      f"its forward-Euler limit {euler:.4g} s")
    table.add_row("steps to t_end", f"about {int(np.ceil(case.time.t_end / limits[binding]))}")
    table.add_row("memory", f"about {model.memory_estimate() / 2**20:.1f} MiB of particle arrays")
    out.print(table)


@app.command()
def plugins():
    """List every discovered plugin with its group, distribution and status (ok, broken, clash);
    the reason for each one that is not ok follows the table, one line each."""
    listing = registry.all_plugins()
    for group in dict.fromkeys(p.group for p in listing):  # one table a group, in registry order
        table = Table(title=group, title_justify="left", box=box.SIMPLE_HEAD, show_edge=False, pad_edge=False,
                      collapse_padding=True)
        for column in ("name", "status", "distribution"):
            table.add_column(column, no_wrap=True)
        table.add_column("target", overflow="fold")  # the long one gives way on a narrow terminal
        for p in listing:
            if p.group == group:
                status = "[red]clash[/]" if p.rivals else "[red]broken[/]" if p.problem else "[green]ok[/]"
                table.add_row(p.name, status, f"{p.distribution} {p.version}", p.target)
        out.print(table)
    unusable = [p for p in listing if p.status != "ok"]
    if unusable:
        out.print()
    for p in unusable:
        out.print(f"{p.group} '{p.name}' ({p.provenance}): {p.status}", markup=False, highlight=False, soft_wrap=True)


@analyze_app.command("surface")
def analyze_surface(
    kernel: str = typer.Option("gaussian", help="registered kernel name"),
    dim: int = typer.Option(2, min=2, max=3, help="space dimension"),
    out_file: Path = typer.Option(..., "--out", help="netCDF file for the tensors over d/h"),
    plot: Optional[Path] = typer.Option(None, help="PNG of the profiles"),
    points: int = typer.Option(61, min=2, help="number of d/h values from 0 to the support"),
):
    """Section-IV tensors (F, G for MG; N, M for Morris) against the distance to a flat free surface."""
    from ..analysis.surface import plot_surface_tensors, surface_tensors

    try:
        k = registry.get("kernel", kernel)
    except registry.UnknownPlugin as exc:
        fail(f"--kernel: {exc}")
    cli_outputs.writable_file("--out", out_file, "surface.nc")
    if plot is not None:
        cli_outputs.writable_file("--plot", plot, "surface.png")
    ds = surface_tensors(k, dim, np.linspace(0.0, k.support, points))
    print(cli_outputs.write_netcdf(ds, out_file))
    cli_outputs.write_plot(plot_surface_tensors, ds, plot)


for command in (cli_runner.sweep, cli_runner.status, cli_runner.report, cli_outputs.export, cli_outputs.plot,
                cli_outputs.schema):
    app.command()(command)
analyze_app.command("profile")(cli_analysis.profile)
app.command()(cli_analysis.budget)


def main() -> None:
    try:
        app()
    except KeyboardInterrupt as exc:  # a stop signal outside a run's own handling (sphflow.run.stopping)
        err.print(f"[red]interrupted[/]{f': {exc}' if str(exc) else ''}", soft_wrap=True)
        sys.exit(INTERRUPTED_EXIT)
    except Exception as exc:
        if os.environ.get(SHOW_TRACEBACK) == "1":
            raise
        sys.exit(internal_error(exc))
