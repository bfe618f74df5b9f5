"""sphflow-tait's pressure gradient: a term of a group sphflow's core knows only from its table,
registered and run from this distribution alone.

References are analytic: p_j - p_i = 0 exactly for a uniform pressure, so the difference form
gives no acceleration at all, where the sum form gives 2 p sum_j V_j grad W on a disordered
cloud; and a linear pressure p = G . x gives -(1/rho) G times the kernel's first lattice moment,
written out in numpy.
"""
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from sphflow.model import registry
from sphflow.loop.rhs import Physics, evaluate
from sphflow_tait.pressure_gradient import PRESSURE_GRADIENT

SPHFLOW = Path(sys.executable).with_name("sphflow")
STRETCH = Path(__file__).resolve().parents[3] / "cases" / "stretch.yaml"
DX, H, RHO0, C0 = 0.1, 0.15, 1.0, 10.0
QUICK = ("--set", "discretization.resolution=20", "--set", "time.t_end=0.05", "--set", "output.every=0.025")


def sphflow(*args):
    return subprocess.run([str(SPHFLOW), *map(str, args)], capture_output=True, text=True, timeout=600,
                          env={**os.environ, "COLUMNS": "200"})


def grid(n=15, jitter=0.0, seed=5):
    rng = np.random.default_rng(seed)
    g = (np.arange(n) - (n - 1) / 2) * DX
    x = np.stack(np.meshgrid(g, g, indexing="ij"), -1).reshape(-1, 2)
    return x + rng.uniform(-jitter, jitter, x.shape) * DX


def acceleration(pressure, x, rho):
    """The inviscid acceleration of particles at rest (the linear law: p = c0^2 (rho - rho0))."""
    m = rho * DX**2
    r = evaluate(x, np.zeros_like(x), rho, m, Physics(dim=2, h=H, rho0=RHO0, c0=C0, mu=0.0),
                 pressure_gradient=pressure)
    return r.acc


def test_registered_by_this_distribution():
    info = registry.info("pressure_gradient", "difference")
    assert info.distribution == "sphflow-tait"
    assert info.target == "sphflow_tait.pressure_gradient:PRESSURE_GRADIENT"
    assert registry.get("pressure_gradient", "difference") is PRESSURE_GRADIENT


def test_a_uniform_pressure_moves_nothing():
    x = grid(jitter=0.3)
    rho = np.full(len(x), 1.01 * RHO0)  # p = 0.01 c0^2 everywhere
    assert np.all(acceleration("difference", x, rho) == 0.0)
    assert np.abs(acceleration("sum", x, rho)).max() > 1e-2 * C0**2 * 0.01 / DX  # the background's spurious force


def test_a_linear_pressure_gives_its_gradient_times_the_lattice_moment():
    """p = c0^2 (rho - rho0) with rho = rho0 (1 + 0.01 y / L) on a lattice with V_j = dx^2: the
    form gives a_y,i = -(1/rho_i) dp/dy M_i exactly, M_i = -sum_j V_j fr_ij (y_i - y_j)^2 the
    kernel's first lattice moment (numpy, with the kernel's own gradient factor); M_i = 1 - 7.8e-4
    at the particles more than a support from the edge (h/dx = 1.5, measured). Round-off allowed."""
    x = grid(n=21)
    rho = RHO0 * (1.0 + 0.01 * x[:, 1])
    a = acceleration("difference", x, rho)
    rij = x[:, None, :] - x[None, :, :]
    q2 = (rij**2).sum(-1) / H**2
    dwq = np.vectorize(registry.get("kernel", "gaussian").dwq.py_func)
    fr = np.where((q2 < 9.0 * (1 - 1e-12)) & (q2 > 0), dwq(q2, 2) / H**4, 0.0)
    moment = -(DX**2 * fr * rij[..., 1] ** 2).sum(axis=1)
    expected = -C0**2 * 0.01 * RHO0 / rho * moment
    np.testing.assert_allclose(a[:, 1], expected, rtol=1e-10, atol=1e-12 * np.abs(expected).max())
    inside = np.all(np.abs(x) < x.max() - 3 * H - 1e-9, axis=1)
    assert np.abs(a[inside, 0]).max() < 1e-12 * np.abs(expected).max()  # no force across the gradient


def test_the_stretching_square_runs_with_it(tmp_path):
    check = sphflow("validate", STRETCH, "--set", "physics.pressure_gradient=difference", *QUICK)
    assert check.returncode == 0, check.stderr
    assert "difference" in check.stdout and "not the energy partner of continuity 'volume'" in check.stdout
    runs = {}
    for name in ("sum", "difference"):
        res = sphflow("run", STRETCH, "--out", tmp_path, "--set", f"name={name}", "--set",
                      f"physics.pressure_gradient={name}", *QUICK)
        assert res.returncode == 0, res.stderr
        runs[name] = xr.load_dataset(tmp_path / f"{name}.nc")
    ds = runs["difference"]
    assert ds.attrs["status"] == "completed"
    assert ds.attrs["plugin_physics_pressure_gradient"].startswith("difference (sphflow-tait 0.1.0")
    assert np.all(np.isfinite(ds.kinetic_energy.values))
    # the term ran: at a free surface the two forms differ (the sum form's p_i term stands in for
    # the missing neighbours' p = 0), so the histories part after the first frame
    assert ds.kinetic_energy.values[0] == runs["sum"].kinetic_energy.values[0]
    assert ds.kinetic_energy.values[-1] != pytest.approx(runs["sum"].kinetic_energy.values[-1], rel=1e-6)
