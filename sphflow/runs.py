"""One run end to end: case -> model -> simulation -> run dataset on disk."""
from __future__ import annotations

import signal
import time
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

from . import __version__, registry
from .compose import Model, compose
from .config import Case
from .output import Recorder
from .plugin import Frame
from .simulation import Simulation


@dataclass
class RunResult:
    path: Path
    status: str
    message: str
    wall_time_s: float
    steps: int
    rhs_evaluations: int
    n_particles: int


def _diagnostics(model: Model):
    """(plugin, validated options) of every diagnostic the case records."""
    return list(zip(model.diagnostics, (c.opts for c in model.case.output.diagnostics)))


def _variables(model: Model) -> dict:
    out = {}
    for diag, opts in _diagnostics(model):
        out.update(diag.variables(model.dim, opts))
    return out


def _plugin_attrs(model: Model) -> dict[str, str]:
    attrs = {}
    for key, kind, choice in model.case.plugin_choices():
        i = registry.info(kind, choice.name)
        attrs[f"plugin_{key.replace('.', '_')}"] = f"{choice.name} ({i.distribution} {i.version}, {i.target})"
    return attrs


class StopFlag:
    """Set by SIGINT/SIGTERM; the time loop polls it and stops cleanly between steps."""

    def __init__(self):
        self.signum: int | None = None

    def __call__(self) -> bool:
        return self.signum is not None


@contextmanager
def stop_on_signals():
    """SIGINT or SIGTERM asks the run to stop and finish its dataset; a second one aborts."""
    flag = StopFlag()

    def handler(signum, frame):
        if flag.signum is not None:
            raise KeyboardInterrupt
        flag.signum = signum

    previous = {s: signal.signal(s, handler) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield flag
    finally:
        for s, h in previous.items():
            signal.signal(s, h)


def run_case(case: Case, out_dir: Path, on_step: Callable[[float, int], None] | None = None,
             should_stop: Callable[[], bool] = lambda: False) -> RunResult:
    """Run ``case`` and write ``out_dir/<case.name>.nc``; never raises for a run that goes bad."""
    start = time.perf_counter()
    model = compose(case)
    sim = Simulation(model)
    P = sim.particles
    attrs = {
        "title": f"sphflow run {case.name}",
        "case": case.to_yaml(),
        "n_particles": P.n,
        "dim": P.dim,
        "dx": model.dx,
        "h": model.h,
        "sphflow_version": __version__,
        "Conventions": "CF-1.10",
        **_plugin_attrs(model),
        **{f"reference_{k}": v for k, v in sim.reference.items()},
    }
    recorder = Recorder(Path(out_dir) / f"{case.name}.nc", _variables(model), attrs,
                        (P.n, P.dim) if case.output.snapshots else None)

    def on_frame(frame: Frame) -> None:
        values = {}
        for diag, opts in _diagnostics(model):
            values.update(diag.compute(frame, opts))
        snapshot = None
        if case.output.snapshots:
            order = P.in_creation_order()
            snapshot = {"x": P.x[order], "v": P.v[order], "rho": P.rho[order], "p": sim.rhs_fn.p[order]}
        recorder.append(frame.t, values, snapshot)

    outcome = sim.run(on_frame, on_step, should_stop)
    wall = time.perf_counter() - start
    path = recorder.finish(outcome.status, {
        "message": outcome.message,
        "wall_time_s": wall,
        "rhs_evaluations": sim.rhs_fn.evaluations,
        "steps": outcome.steps,
        "t_reached": outcome.t,
        "pairs_last_rhs": int(sim.rhs_fn.npairs.sum()),
    })
    return RunResult(path, outcome.status, outcome.message, wall, outcome.steps, sim.rhs_fn.evaluations, P.n)

