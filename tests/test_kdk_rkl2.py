"""kdk_rkl2: the RKL2 recursion against its stability polynomial, the stage count, dt control,
the refusal of a stage cap that cannot reach the step, and walls."""
import numpy as np
import pytest
import xarray as xr
from numpy.polynomial import Legendre, Polynomial, legendre

from sphflow.model.compose import compose
from sphflow.case.load import load_case
from sphflow.case.overrides import parse_overrides
from sphflow.errors import CaseError
from support import sphflow
from sphflow_std.integrators.kdk_rkl2 import EULER_VISCOUS_NUMBER, coefficients, reach, stages_for

STRETCH = "cases/stretch.yaml"


def amplification(s: int, z: np.ndarray) -> np.ndarray:
    """One RKL2 step of tau on dv/dt = lambda v, z = lambda tau, by the recursion itself."""
    mu, nu, mut, gat = coefficients(s)
    y0 = np.ones_like(z)
    prev2, prev = y0, y0 + mut[1] * z * y0
    for j in range(2, s + 1):
        prev2, prev = prev, mu[j] * prev + nu[j] * prev2 + (1 - mu[j] - nu[j]) * y0 + mut[j] * z * prev + gat[j] * z * y0
    return prev


def legendre_form(s: int, z: np.ndarray) -> np.ndarray:
    """R_s(z) = a_s + b_s P_s(1 + w1 z), w1 = 4 / (s^2 + s - 2) (Meyer, Balsara & Aslam 2014)."""
    b = (s * s + s - 2) / (2 * s * (s + 1))
    return (1 - b) + b * legendre.legval(1 + 4 / (s * s + s - 2) * z, [0] * s + [1])


@pytest.mark.parametrize("s", [2, 3, 4, 5, 8, 13, 20, 40])
def test_the_recursion_is_the_legendre_polynomial_bounded_on_its_interval(s):
    """|R_s(z)| <= 1 for z = lambda tau in [-(s^2 + s - 2)/2, 0]: tau <= dt_FE (s^2 + s - 2)/4 with
    forward Euler's z >= -2 (lambda >= -2 / dt_FE)."""
    z = np.linspace(-(s * s + s - 2) / 2, 0.0, 4001)
    r = amplification(s, z)
    assert np.allclose(r, legendre_form(s, z), rtol=0, atol=1e-10)
    assert np.abs(r).max() <= 1 + 1e-10


@pytest.mark.parametrize("s", [2, 4, 6, 10])
def test_the_interval_is_tight(s):
    """Just beyond the left end the even-s polynomial exceeds 1: the bound is the stable reach."""
    assert amplification(s, np.array([-(s * s + s - 2) / 2 * 1.02]))[0] > 1.0


@pytest.mark.parametrize("s", [2, 3, 7, 20])
def test_second_order(s):
    """R_s(z) = 1 + z + z^2/2 + O(z^3) (the recursion is this polynomial: the test above)."""
    b = (s * s + s - 2) / (2 * s * (s + 1))
    p = (1 - b) + b * Legendre.basis(s).convert(kind=Polynomial)(Polynomial([1, 4 / (s * s + s - 2)]))
    assert np.allclose(p.coef[:3], [1.0, 1.0, 0.5], rtol=0, atol=1e-8)  # s = 20: conversion round-off 1e-10


def test_stage_count_is_the_fewest_stable():
    for ratio in [0.0, 0.3, 1.0, 1.0 + 1e-12, 2.5, 2.5000001, 4.5, 7.0, 33.3, 500.0] + [reach(s) for s in range(2, 60)]:
        s = stages_for(ratio, 1.0)
        assert s >= 2 and reach(s) >= ratio
        assert s == 2 or reach(s - 1) < ratio


def _model(*overrides):
    return compose(load_case(STRETCH, parse_overrides(list(overrides))))


def test_dt_is_set_without_the_viscous_limit_which_goes_to_the_stages():
    """kdk_rkl2 steps at the acoustic limit; rk4 keeps its viscous limit."""
    rkl, rk4 = _model("discretization.resolution=160", "time.integrator=kdk_rkl2"), _model("discretization.resolution=160")
    assert set(rkl.dt_limits(0.0, 0.0)) == {"acoustic"}
    assert set(rk4.dt_limits(0.0, 0.0)) == {"acoustic", "viscous"}
    assert rkl.viscous_step() == pytest.approx(EULER_VISCOUS_NUMBER * rkl.h**2 / 0.05)
    # at L/dx = 160 the acoustic step is 3.3 forward-Euler viscous steps: 4 stages
    assert stages_for(rkl.largest_step()[1], rkl.viscous_step()) == 4


def test_a_stage_cap_that_cannot_reach_the_step_is_refused():
    with pytest.raises(CaseError, match="needs 4 RKL2 stages.*max_stages = 3; raise max_stages to at least 4"):
        _model("discretization.resolution=160", "time.integrator={name: kdk_rkl2, max_stages: 3}")
    _model("discretization.resolution=160", "time.integrator={name: kdk_rkl2, max_stages: 4}")


def test_a_stage_cap_below_two_is_refused_by_the_options():
    with pytest.raises(CaseError, match="max_stages"):
        _model("time.integrator={name: kdk_rkl2, max_stages: 1}")


@pytest.mark.validation
def test_stretching_square_far_beyond_the_viscous_limit_matches_rk4(tmp_path):
    """The stretching square at L/dx = 40, Re = 2 (nu = 0.5, so the viscous term is stiff at the
    acoustic step: dt = 1.43e-3 is 7.1 forward-Euler viscous steps and 5.1 of rk4's), to t A0 =
    0.2: kdk_rkl2's E_k(t)/E_k0 is rk4's to the 1e-3 of E_k0 the scheme is required to keep (RK4,
    at dt 2.8e-4, serves as the time-converged reference; the measured largest difference over
    the frames was 1.5e-5, E_k(0.2)/E_k0 0.012922 against 0.012922, on 2026-12-20), with at most
    half of rk4's right-hand sides (measured 1226 against 2901). Plain Strang splitting (the
    balance c held at 0) differs by 3.7e-3 here and fails."""
    sets = ["discretization.resolution=40", "fluid.nu=0.5", "time.t_end=0.2", "output.diagnostics=[energy]"]
    model = _model(*sets, "time.integrator=kdk_rkl2")
    assert model.largest_step()[1] > 7 * model.viscous_step()
    energies, evaluations = {}, {}
    for integrator in ("rk4", "kdk_rkl2"):
        res = sphflow("run", STRETCH, "--out", tmp_path / integrator,
                      *[a for s in sets + [f"time.integrator={integrator}"] for a in ("--set", s)])
        assert res.returncode == 0, res.stderr
        with xr.open_dataset(res.stdout.strip().splitlines()[-1]) as ds:
            assert ds.attrs["status"] == "completed"
            energies[integrator] = (ds.kinetic_energy / ds.kinetic_energy[0]).values
            evaluations[integrator] = int(ds.attrs["rhs_evaluations"])
    assert np.abs(energies["kdk_rkl2"] - energies["rk4"]).max() <= 1e-3
    assert evaluations["kdk_rkl2"] <= 0.5 * evaluations["rk4"]


def test_couette_start_up_between_walls_of_their_own_velocity_matches_kick_drift_kick(tmp_path):
    """kdk_rkl2 runs, and is accurate, at walls whose viscous pairs see the walls' own velocity
    (dummy_wall slip: wall_velocity; refused until its stages recomputed those walls' density
    and volume, which tests/test_viscous_only.py checks bit for bit): the Couette start-up at
    L/dx = 15 (the acoustic step 6.3 times the viscous limit 0.125 h^2/nu) to t = 0.3 s, where the
    profile is still developing. Its error against the exact start-up series is kick_drift_kick's
    to 1e-3, the accuracy docs/numerics.md requires of the split (measured on 2026-12-21: 3.0e-4
    at most, at t = 0.05 s, with 572 right-hand sides against 854; at L/dx = 20 to 1 s, 0.12202 /
    0.12186 at t = 0.05 s, 0.026273 / 0.026273 at 1 s, 2,822 right-hand sides against 5,022),
    with fewer right-hand sides."""
    sets = ["discretization.resolution=15", "time.t_end=0.3", "physics.boundaries.0.slip=wall_velocity",
            "output.diagnostics=[velocity_error]"]
    errors, evaluations = {}, {}
    for integrator in ("kick_drift_kick", "kdk_rkl2"):
        res = sphflow("run", "cases/couette.yaml", "--out", tmp_path / integrator,
                      *[a for s in sets + [f"time.integrator={integrator}"] for a in ("--set", s)])
        assert res.returncode == 0, res.stderr
        with xr.open_dataset(res.stdout.strip().splitlines()[-1]) as ds:
            assert ds.attrs["status"] == "completed"
            errors[integrator] = ds.velocity_error_l2.values[1:]  # relative to a profile that is 0 at t = 0
            evaluations[integrator] = int(ds.attrs["rhs_evaluations"])
    assert np.abs(errors["kdk_rkl2"] - errors["kick_drift_kick"]).max() <= 1e-3
    assert evaluations["kdk_rkl2"] < evaluations["kick_drift_kick"]
