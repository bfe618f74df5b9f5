"""sphflow-takeda's own tests: the sphflow conformance kit, the formula, and a case run by name."""
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from sphflow.model import registry
from sphflow.plugin import OperatorContext
from sphflow.loop.rhs import Physics, evaluate
from sphflow.testing import check_operator, operator_checks
from sphflow_takeda.operator import OPERATOR, TakedaOptions, interior_limit


def test_registered_by_this_distribution():
    info = registry.info("viscous", "takeda")
    assert info.distribution == "sphflow-takeda" and info.target == "sphflow_takeda.operator:OPERATOR"
    assert registry.get("viscous", "takeda") is OPERATOR and OPERATOR.uses_d2w


def test_conformance_kit():
    """Interior limit (1, 1 + lambda/mu), linear momentum, pair symmetry, finite results in 2D and 3D;
    angular momentum is not declared, so the kit asserts nothing about it."""
    checks = check_operator("takeda")
    assert {c.status for c in checks if c.name == "angular momentum"} == {"skip"}
    # with a bulk viscosity the declared limit moves and the operator follows it
    check_operator("sphflow_takeda.operator:OPERATOR", options={"bulk_over_mu": 2.0}, dims=(3,))


def test_declared_limit_is_stokes_by_default():
    for dim, b in ((2, 0.0), (3, 1.0 / 3.0)):
        ctx = OperatorContext(dim=dim, h=0.1, mu=1.0, rho0=1.0, c0=1.0)
        assert interior_limit(ctx, TakedaOptions()) == pytest.approx((1.0, b))
    ctx = OperatorContext(dim=3, h=0.1, mu=1.0, rho0=1.0, c0=1.0)
    assert interior_limit(ctx, TakedaOptions(bulk_over_mu=2.0)) == pytest.approx((1.0, 1.0 + 2.0 - 2.0 / 3.0))


def test_the_truncated_gaussian_shifts_the_limit_and_the_kit_shows_it():
    """W'(3h) != 0 for the Gaussian cut at 3h: the continuous Takeda Laplacian is 0.977 mu lap u in 3D,
    the measured a of the kit (smooth-edged kernels such as Wendland C2 have no such deficit)."""
    detail = next(c.detail for c in operator_checks("takeda", dims=(3,)) if c.name == "interior consistency")
    a = float(detail.split("measured (a, b) = (")[1].split(",")[0])
    assert 0.96 < a < 0.985


@pytest.mark.parametrize("dim", [2, 3])
def test_pair_loop_equals_the_tensor_formula(dim):
    """sum_j V_j [mu lap W u_ji + (lambda + mu) grad grad W . u_ji] written out with numpy (PHYSICS.md 1.4)."""
    rng = np.random.default_rng(4)
    dx, n_side = 0.1, 6
    g = (np.arange(n_side) - (n_side - 1) / 2) * dx
    x = np.stack(np.meshgrid(*([g] * dim), indexing="ij"), -1).reshape(-1, dim)
    x = x + rng.uniform(-0.25, 0.25, x.shape) * dx
    v = rng.normal(size=x.shape)
    rho = rng.uniform(0.9, 1.1, len(x))
    m = rho * dx**dim
    h, mu, zeta = 1.5 * dx, 0.3, 0.2
    lam = zeta - 2.0 * mu / dim
    r = evaluate(x, v, rho, m, Physics(dim=dim, h=h, rho0=1.0, c0=1.0, mu=mu), "gaussian", "takeda",
                 TakedaOptions(bulk_over_mu=zeta / mu))
    k = registry.get("kernel", "gaussian")
    vol = m / rho
    expected = np.zeros_like(x)
    for i in range(len(x)):
        for j in range(len(x)):
            rij = x[i] - x[j]
            s = math.sqrt(rij @ rij)
            if i == j or s >= k.support * h:
                continue
            e = rij / s
            w1 = k.dw(s / h, dim) / h ** (dim + 1)
            w2 = k.d2w(s / h, dim) / h ** (dim + 2)
            hess = w2 * np.outer(e, e) + w1 / s * (np.eye(dim) - np.outer(e, e))
            uji = v[j] - v[i]
            expected[i] += vol[j] * (mu * np.trace(hess) * uji + (lam + mu) * hess @ uji)
    got = r.acc_viscous * rho[:, None]
    np.testing.assert_allclose(got, expected, rtol=1e-10, atol=1e-11 * np.abs(expected).max())


CASE = """
name: takeda_stretch
scene: {name: square_patch, L: 1.0, A0: 1.0}
fluid: {rho0: 1.0, nu: 0.05, c0: 10.0}
discretization: {resolution: 12, kernel: gaussian}
physics: {viscous: takeda}
time: {t_end: 0.02}
output: {every: 0.01}
"""


def test_a_case_runs_it_by_name(tmp_path):
    case = tmp_path / "case.yaml"
    case.write_text(CASE)
    sphflow = Path(sys.executable).with_name("sphflow")
    res = subprocess.run([str(sphflow), "run", str(case), "--out", str(tmp_path)], capture_output=True, text=True,
                         timeout=600)
    assert res.returncode == 0, res.stderr
    import xarray as xr

    with xr.open_dataset(tmp_path / "takeda_stretch.nc") as ds:
        assert ds.attrs["status"] == "completed"
        assert ds.attrs["plugin_physics_viscous"].startswith("takeda (sphflow-takeda")
        assert np.isfinite(ds.viscous_power.values).all() and (ds.viscous_power.values < 0).all()
