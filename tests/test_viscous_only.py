"""The viscous-only entry of the generated loop (issue 21): what kdk_rkl2's RKL2 stages evaluate
instead of a whole right-hand side, and the viscous operators' compile-time beta = 0."""
import dataclasses

import numpy as np
import pytest

from sphflow.case.load import load_case
from sphflow.case.overrides import parse_overrides
from sphflow.loop.codegen import source_for
from sphflow.model.compose import compose
from sphflow.plugin import bind_viscous
from sphflow.run.simulation import Simulation
from sphflow.testing.integrators import DIM, N, Oscillators
from sphflow_std.integrators.kdk_rkl2 import KdkRkl2, stages_for

CASES = [  # walls in the viscous pairs with the extrapolated velocity and with their own (their density
    # and volume, from the fluid's pressure, enter the pairs), the latter across a periodic axis too;
    # free-slip walls (no fluid-wall viscous pairs); a free surface with beta != 0
    ("cases/cavity.yaml", ["discretization.resolution=12", "output.diagnostics=[energy]"]),
    ("cases/cavity.yaml", ["discretization.resolution=12", "output.diagnostics=[energy]",
                           "physics.boundaries.0.slip=wall_velocity"]),
    ("cases/cavity.yaml", ["discretization.resolution=12", "output.diagnostics=[energy]",
                           "physics.boundaries.0.slip=free_slip"]),
    ("cases/poiseuille.yaml", ["discretization.resolution=15", "output.diagnostics=[energy]",
                               "physics.boundaries.0.slip=wall_velocity"]),
    ("cases/stretch.yaml", ["discretization.resolution=12", "physics.viscous=morris"]),
]


def _model(case, sets):
    return compose(load_case(case, parse_overrides(sets)))


@pytest.mark.parametrize("case, sets", CASES)
def test_the_viscous_entry_is_bit_for_bit_the_whole_right_hand_sides_viscous_part(case, sets):
    """At the positions of the last right-hand side, after v and rho moved (the kick that ends a
    kick-drift-kick half moves both): the fluid's volumes and the walls' velocity must be
    recomputed, or the sums differ. Twice at each of two sets of positions: the second call
    reuses the pairs the first found, and a right-hand side at moved positions renews them."""
    sim = Simulation(_model(case, sets))
    P, r = sim.particles, sim.rhs_fn
    fl = P.fluid
    rng = np.random.default_rng(3)
    for moved in (False, True):
        if moved:
            P.x[fl] += rng.normal(0.0, 0.01 * sim.model.dx, P.x[fl].shape)
        sim.rhs(0.0, P.x, P.v, P.rho)
        P.rho[fl] *= rng.uniform(0.99, 1.01, P.rho[fl].shape)
        for _ in range(2):
            P.v[fl] += rng.normal(0.0, 0.1, P.v[fl].shape)
            alone = sim.viscous(0.0, P.x[fl], P.v[fl], P.rho[fl]).copy()
        sim.rhs(0.0, P.x, P.v, P.rho)
        assert np.abs(alone).max() > 0.0
        assert np.array_equal(alone, r.acc_viscous)
    assert (r.evaluations, r.viscous_evaluations) == (8, 4)


def _oscillators(with_evaluator: bool, steps: int = 10):
    """kdk_rkl2 on the kit's stiff oscillators (dt = 20 forward-Euler limits), bound with or
    without the viscous-only evaluator."""
    problem = Oscillators(damping=(200.0, 400.0))
    x, v, rho = problem.initial()
    rhs, log = problem.rhs_for(x, v, rho)
    integ = KdkRkl2(N, DIM, None)
    integ.bind_viscous(lambda: log["viscous"], problem.euler_step,
                       **({"viscous": log["viscous_only"]} if with_evaluator else {}))
    dt = 20.0 * problem.euler_step
    for k in range(steps):
        integ.step(k * dt, dt, x, v, rho, rhs)
    return (x, v, rho), log, stages_for(dt, problem.euler_step) * steps


def test_kdk_rkl2_stages_take_the_viscous_evaluator_and_step_bit_identically():
    """The stages call the evaluator, not the right-hand side (3 of those a step, one more on the
    first), and the state is the one of stages that call the whole right-hand side."""
    state, log, stages = _oscillators(with_evaluator=True)
    whole, log_whole, _ = _oscillators(with_evaluator=False)
    assert log["viscous_calls"] == stages and log["calls"] - stages == 3 * 10 + 1
    assert log_whole["viscous_calls"] == 0 and log_whole["calls"] == log["calls"]
    assert all(np.array_equal(a, b) for a, b in zip(state, whole))


def test_an_integrator_written_for_two_arguments_is_still_bound():
    """sphflow.plugin.bind_viscous gives the evaluator only to a bind_viscous that takes it."""
    got = {}

    class Old:
        def bind_viscous(self, viscous_part, dt_euler):
            got["old"] = (viscous_part, dt_euler)

    class New:
        def bind_viscous(self, viscous_part, dt_euler, viscous=None):
            got["new"] = (viscous_part, dt_euler, viscous)

    part, evaluator = object(), object()
    bind_viscous(Old(), part, 0.5, evaluator)
    bind_viscous(New(), part, 0.5, evaluator)
    assert got == {"old": (part, 0.5), "new": (part, 0.5, evaluator)}


@pytest.mark.parametrize("viscous, dropped", [("monaghan_gingold", True), ("artificial", True), ("morris", False)])
def test_an_operator_declaring_zero_beta_has_its_term_dropped_at_compile_time(viscous, dropped):
    """Both the whole and the viscous-only sums (datasets bit-identical: benchmarks/compare_trees.py)."""
    model = _model("cases/stretch.yaml", [f"physics.viscous={viscous}"])
    source = source_for(model.scheme().loop_spec(model.dim))
    assert source.count("def _particle_viscous(") == 1
    assert source.count("beta * ux0") == (0 if dropped else 2)


def _count_calls(monkeypatch, module, name):
    """Calls of ``module.name`` from now on, counted in the returned list's length."""
    calls, real = [], getattr(module, name)
    monkeypatch.setattr(module, name, lambda *args: (calls.append(1), real(*args))[1])
    return calls


@pytest.mark.parametrize("case, sets", CASES)
def test_a_right_hand_side_keeping_its_pairs_spares_the_stages_the_pair_search(case, sets, monkeypatch):
    """With ``keep_pairs`` the whole sum's first pass leaves the pairs where viscous_pairs would,
    so the stages after it are bit for bit the whole sum's viscous part with viscous_pairs never
    called; the pairs are those viscous_pairs finds, row for row."""
    sim = Simulation(_model(case, sets))
    P, r = sim.particles, sim.rhs_fn
    fl, nf = P.fluid, r.n_fluid
    r.keep_pairs = True
    searched = _count_calls(monkeypatch, r.loop, "viscous_pairs")
    rng = np.random.default_rng(5)
    P.v[fl] += rng.normal(0.0, 0.1, P.v[fl].shape)  # a flow in every case (the free-slip cavity starts at rest)
    for moved in (False, True):
        if moved:
            P.x[fl] += rng.normal(0.0, 0.01 * sim.model.dx, P.x[fl].shape)
        sim.rhs(0.0, P.x, P.v, P.rho)
        whole = r.acc_viscous.copy()
        alone = sim.viscous(0.0, P.x[fl], P.v[fl], P.rho[fl])
        assert np.abs(alone).max() > 0.0
        assert np.array_equal(alone, whole)
        P.v[fl] += rng.normal(0.0, 0.1, P.v[fl].shape)
        alone = sim.viscous(0.0, P.x[fl], P.v[fl], P.rho[fl]).copy()
        sim.rhs(0.0, P.x, P.v, P.rho)
        assert np.array_equal(alone, r.acc_viscous)
    assert searched == []
    nb = r.neighbours
    count, pair_j, pair_fr = np.zeros(nf, np.int64), np.zeros(len(nb.nbr), np.int64), np.zeros(len(nb.nbr))
    r.loop.viscous_pairs(P.x, r.phys.h, nf, nb.offsets, nb.nbr, count, pair_j, pair_fr)
    assert np.array_equal(count, r.npairs[:nf])
    for i in range(nf):
        row = slice(nb.offsets[i], nb.offsets[i] + count[i])
        assert np.array_equal(pair_j[row], r._stage_j[row]) and np.array_equal(pair_fr[row], r._stage_fr[row])


def test_under_kdk_rkl2_no_stage_searches_the_pairs_again(monkeypatch):
    """A run keeps the pairs (the integrator takes the viscous-only evaluator) and its stages
    never call viscous_pairs; a run with whole-right-hand-side stages does not keep them."""
    sim = Simulation(_model("cases/stretch_rkl2.yaml", ["discretization.resolution=12", "time.t_end=0.02"]))
    assert sim.rhs_fn.keep_pairs
    searched = _count_calls(monkeypatch, sim.rhs_fn.loop, "viscous_pairs")
    sim.run(lambda frame, index: None)
    assert sim.rhs_fn.viscous_evaluations > 0 and searched == []
    assert not Simulation(_model("cases/stretch.yaml", ["discretization.resolution=12"])).rhs_fn.keep_pairs


def test_the_stages_leave_the_pressure_alone_unless_walls_enter_the_viscous_pairs():
    """The viscous stages recompute the fluid's pressure only where walls in the viscous pairs
    need it for their state; elsewhere (free-slip walls, the free-surface stretch) only the volumes."""
    for case, sets in CASES:
        model = _model(case, sets)
        recomputed = model.scheme().loop_spec(model.dim).wall_viscosity is not None
        sim = Simulation(model)
        P, r = sim.particles, sim.rhs_fn
        sim.rhs(0.0, P.x, P.v, P.rho)
        p, vol = r.p.copy(), r.vol.copy()
        r.p[:], r.vol[:] = np.nan, np.nan
        sim.viscous(0.0, P.x[P.fluid], P.v[P.fluid], P.rho[P.fluid])
        assert np.array_equal(r.vol[P.fluid], vol[P.fluid])
        assert np.array_equal(r.p[P.fluid], p[P.fluid]) if recomputed else np.isnan(r.p[P.fluid]).all()


def test_the_loop_reads_zero_beta_from_the_spec_the_scheme_sets():
    """The scheme sets LoopSpec.zero_beta from its resolved operator; codegen reads the flag
    (a spec saying otherwise keeps the beta term)."""
    model = _model("cases/stretch.yaml", ["physics.viscous=monaghan_gingold"])
    spec = model.scheme().loop_spec(model.dim)
    assert spec.zero_beta
    assert source_for(dataclasses.replace(spec, zero_beta=False)).count("beta * ux0") == 2
