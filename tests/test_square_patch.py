"""The stretching square at t = 0: exact initial pressure and the paper's energetics."""
import numpy as np
import pytest

from sphflow.model.compose import compose
from sphflow.case.load import load_case
from sphflow.run.simulation import Simulation
from sphflow_std.scenes.square_pressure import initial_pressure

CASE = "cases/stretch.yaml"
MU = 0.05  # rho0 nu of cases/stretch.yaml (Re = 20)


def test_pressure_matches_physics_md_values():
    """PHYSICS.md 5.2 (rho = A0 = L = 1, mu = 0.05), an independent series evaluation."""
    pts = {(0, 0): 0.147343, (0.25, 0): 0.14186, (0, 0.25): 0.08748, (0.49, 0): 0.10332, (0, 0.49): -0.09001}
    x, y = np.array(list(pts)).T
    p = initial_pressure(x, y, 1.0, 1.0, 1.0, MU)
    np.testing.assert_allclose(p, list(pts.values()), atol=6e-6)


def test_pressure_solves_the_poisson_problem_with_the_stress_free_values():
    """lap p = -2 rho A0^2 inside (5-point stencil, error O(step^2) p'''' ~ 1e-6) and
    p -> +2 mu A0 on x = +-L/2, -2 mu A0 on y = +-L/2 away from the corners."""
    rng = np.random.default_rng(0)
    x, y = rng.uniform(-0.4, 0.4, (2, 50))
    s = 1e-3
    p = lambda a, b: initial_pressure(a, b, 1.0, 1.0, 1.0, MU)
    lap = (p(x + s, y) + p(x - s, y) + p(x, y + s) + p(x, y - s) - 4 * p(x, y)) / s**2
    np.testing.assert_allclose(lap, -2.0, atol=1e-4)
    edge = np.linspace(-0.3, 0.3, 7)
    near = 0.5 - 1e-7
    np.testing.assert_allclose(p(np.full(7, near), edge), 2 * MU, atol=1e-5)
    np.testing.assert_allclose(p(edge, np.full(7, near)), -2 * MU, atol=1e-5)


def initial_frame(resolution, viscous):
    case = load_case(CASE, {"discretization.resolution": resolution, "physics.viscous": viscous})
    sim = Simulation(compose(case))
    return sim.frame(0.0), sim.reference


@pytest.mark.parametrize("resolution,mg,morris", [(20, 0.9534, 0.4425), (40, 1.0017, 0.4688)])
def test_initial_viscous_power(resolution, mg, morris):
    """P_V(0) against the exact -4 mu A0^2 L^2: MG within 10% (the paper's ~5%), Morris about half.

    The frozen-lattice ratios of PHYSICS.md 5.4 (an independent code) are matched to 1e-3.
    """
    for viscous, expected in (("monaghan_gingold", mg), ("morris", morris)):
        frame, ref = initial_frame(resolution, viscous)
        ratio = np.sum(frame.m[:, None] * frame.v * frame.acc_viscous) / ref["dEk_dt_0"]
        assert ratio == pytest.approx(expected, abs=1e-3)
        if viscous == "monaghan_gingold":
            assert abs(ratio - 1) < 0.10
        else:
            assert abs(ratio - 0.5) < 0.10


def test_theoretical_dissipation_rates_on_the_linear_field():
    """The renormalised gradient is exact for u = A0 (x, -y), and sum V = L^2 exactly, so both
    rates equal -4 mu A0^2 L^2 and -2 mu A0^2 L^2 to round-off."""
    frame, ref = initial_frame(20, "monaghan_gingold")
    from sphflow_std.diagnostics.dissipation import DIAGNOSTIC

    rates = DIAGNOSTIC.compute(frame, None)
    assert rates["dissipation_2muDD"] == pytest.approx(ref["dEk_dt_0"], rel=1e-10)
    assert rates["dissipation_mu_gradu2"] == pytest.approx(ref["morris_rate_0"], rel=1e-10)
