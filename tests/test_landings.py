"""What the time loop does where it lands (sphflow/run/simulation.py): only a landing where frames
or checkpoints are due costs a right-hand side and a neighbour-list build; a snapshot alone reads
the state; a checkpoint, on any schedule, is its landing's last callback, and a run resumed from
it goes on from there without repeating anything, bit for bit."""
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from sphflow.case.load import load_case
from sphflow.io.checkpoint import Checkpoint, checkpoint_path
from sphflow.io.output import Recorder, snapshots
from sphflow.model.compose import compose
from sphflow.run import runs
from sphflow.run.runs import run_case
from sphflow.run.schedules import TimeInterval
from sphflow.run.simulation import Callback, Simulation, right_hand_side

ROOT = Path(__file__).resolve().parents[1]
SMALL = {"discretization.resolution": 12, "time.t_end": 0.1, "output.every": 0.01}


def stretch(**sets):
    return compose(load_case(ROOT / "cases" / "stretch.yaml", {**SMALL, **sets}))


def test_a_snapshot_alone_costs_no_right_hand_side_and_no_neighbour_build():
    """At the landings of a schedule off the frames (0.025 s against 0.01 s) the callback gets
    no frame, and the evaluations and list builds are those the step before left."""
    sim = Simulation(stretch())
    after_step, seen = {}, []

    def stepped(t, steps):
        after_step.update(evaluations=sim.rhs_fn.evaluations, builds=sim.rhs_fn.neighbours.builds)

    def snapshot(ev):
        if ev.t not in (0.0, 0.1) and abs(ev.t / 0.01 - round(ev.t / 0.01)) > 1e-6:  # off the frames
            seen.append((ev.frame, sim.rhs_fn.evaluations - after_step["evaluations"],
                         sim.rhs_fn.neighbours.builds - after_step["builds"]))

    sim.run(lambda frame, index: None, stepped, callbacks=[Callback("snapshots", TimeInterval(0.025, 0.1), snapshot)])
    assert len(seen) == 2  # 0.025 and 0.075
    assert seen == [(None, 0, 0)] * 2


def test_the_walls_at_a_snapshot_off_the_frames_are_of_its_time():
    """The tank's snapshot at 0.03 s (frames every 0.1 s): the fluid's pressure is the equation of
    state of its density, the walls' density and pressure what the wall pass of a right-hand side
    gives at that state (up to the order of the neighbour sums, 1e-16 relative as measured; the
    walls of the last RK4 stage, not of the state, are off by some 1e-6), from the state passes
    alone: no right-hand side."""
    model = compose(load_case(ROOT / "cases" / "hydrostatic_tank.yaml", {
        "discretization.resolution": 10, "time.t_end": 0.06, "output.every": 0.1}))
    sim = Simulation(model)
    P, taken = sim.particles, []

    def snapshot(ev):
        if 0.0 < ev.t < 0.06:
            before = sim.rhs_fn.evaluations, sim.rhs_fn.gmax
            p = sim.pressure(ev)
            assert (sim.rhs_fn.evaluations, sim.rhs_fn.gmax) == before
            fresh = right_hand_side(model, P.n, P.n_fluid)
            rho = P.rho.copy()
            fresh(ev.t, P.x.copy(), P.v.copy(), rho, P.m)
            taken.append((p, P.rho.copy(), fresh.p.copy(), rho))

    sim.run(lambda frame, index: None, callbacks=[Callback("snapshots", TimeInterval(0.03, 0.06), snapshot)])
    (p, rho, p_fresh, rho_fresh), = taken
    walls = slice(P.n_fluid, P.n)
    assert P.n > P.n_fluid
    assert np.array_equal(p[:P.n_fluid], model.eos.plugin.pressure(rho[:P.n_fluid], sim.rhs_fn.eprm))
    assert p[walls] == pytest.approx(p_fresh[walls], rel=1e-12, abs=1e-9 * np.abs(p_fresh).max())
    assert rho[walls] == pytest.approx(rho_fresh[walls], rel=1e-14)


def stopped_at(folder: Path, t_stop: float, **sets) -> Checkpoint:
    """Run the small stretch into ``folder`` and stop it (a stop request) at the first step past
    ``t_stop``; the checkpoint it leaves."""
    reached = {"t": 0.0}
    result = run_case(stretch(**sets), folder, on_step=lambda t, steps: reached.update(t=t),
                      should_stop=lambda: reached["t"] > t_stop)
    assert result.status == "interrupted"
    return Checkpoint.load(checkpoint_path(folder / "stretch.nc"))


def test_a_checkpoint_off_the_frames_resumes_bit_for_bit(tmp_path):
    """Checkpoints every 0.045 s, frames every 0.01 s, snapshots every 0.025 s: stopped at 0.06 s,
    the run resumes from its checkpoint at 0.045 s (five frames and two snapshots written) and
    ends with the uninterrupted dataset to the last bit, with as many right-hand sides and
    neighbour-list builds."""
    sets = {"output.checkpoint_every": 0.045, "output.snapshots": True, "output.snapshot_every": 0.025}
    full = run_case(stretch(**sets), tmp_path / "full")
    checkpoint = stopped_at(tmp_path / "cut", 0.06, **sets)
    assert checkpoint.t == pytest.approx(0.045) and checkpoint.frames == 5 and checkpoint.schedules["snapshots"] == 2
    cut = run_case(stretch(**sets), tmp_path / "cut", resume=True)
    assert cut.status == "completed"
    with xr.open_dataset(full.path) as a, xr.open_dataset(cut.path) as b:
        assert a.sizes["time"] == b.sizes["time"] == 11 and snapshots(b).sizes["snapshot_time"] == 5
        xr.testing.assert_identical(a.drop_attrs(), b.drop_attrs())
        for name in ("rhs_evaluations", "neighbour_list_builds", "steps"):
            assert a.attrs[name] == b.attrs[name], name


def test_a_resumed_run_writes_no_frame_twice(tmp_path, monkeypatch):
    """Checkpoints at every frame: a run resumed from the one at 0.06 s (frames 0-6 written)
    writes frames 7-10, each once."""
    checkpoint = stopped_at(tmp_path, 0.065)
    assert checkpoint.t == pytest.approx(0.06)
    written = []
    append = Recorder.append
    monkeypatch.setattr(Recorder, "append", lambda self, t, values, index=None: (written.append(index),
                                                                                  append(self, t, values, index)))
    assert run_case(stretch(), tmp_path, resume=True).status == "completed"
    assert written == [7, 8, 9, 10]
    assert checkpoint.schedules["frames"] == 7


def test_a_frame_asks_for_room_for_itself_and_a_snapshot_for_its_own(tmp_path, monkeypatch):
    """The room each write of the dataset asks for: with snapshots on, the frames ask for what
    they asked for without (a frame carries no snapshot), and the snapshots for their particles."""
    asked = {}

    def recording(folder, needed, what, frame, t):
        asked.setdefault(what.name, set()).add(needed)

    monkeypatch.setattr(runs, "ensure_room", recording)
    monkeypatch.setattr(runs, "_room_to_start", lambda *args: None)  # the room for everything at t = 0
    part = "stretch.nc.part"
    run_case(stretch(), tmp_path / "plain")
    frames_only = asked.pop(part)
    model = stretch(**{"output.snapshots": True, "output.snapshot_every": 0.025})
    run_case(model, tmp_path / "snapshots")
    (frame,) = frames_only
    (snapshot,) = asked[part] - frames_only
    assert asked[part] == {frame, snapshot}
    assert snapshot >= model.n_particles * (2 * model.dim + 2) * 8  # x, v, rho, p in float64
