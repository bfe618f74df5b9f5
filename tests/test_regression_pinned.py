"""Regression guards, not validations: numbers pinned from sphflow's own output.

No independent code or paper gives these values; they are here so that a change of the
numerics that moves them is seen and explained. Each says the commit it was pinned at (and
the date); the unmarked ones were re-run at 91dc825 (2026-12-20) with the same result, the slow
cavity one was not (about 4 minutes on a quiet core). The validations of the same quantities,
against independent references, are in the files named beside them.
"""
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from sphflow.analysis.profiles import continuous_profiles, discrete_profiles
from sphflow.loop.rhs import Physics, evaluate
from sphflow_std.scenes.centrelines import ghia_deviation
from sphflow_std.scenes.cube_patch import SCENE as CUBE
from sphflow.plugin import SceneContext
from support import sphflow

CASES = Path(__file__).resolve().parents[1] / "cases"


@pytest.mark.parametrize("resolution,mg,morris", [(16, 0.8853, 0.4125), (20, 0.9151, 0.4286)])
def test_regression_cube_initial_viscous_power(resolution, mg, morris):
    """Regression guard, pinned from sphflow's own output at 7e558e5 (2026-12-12): P_V(0) over
    the exact -3 mu A0^2 L^3 of the stretching cube (cases/stretch_cube.yaml, MG with K = 10 and
    Morris, h/dx = 4/3), to 1e-3. The physics bounds (MG within 10%, Morris about half) are in
    test_cube_patch.py."""
    ctx = SceneContext(resolution=resolution, rho0=1.0, nu=0.05, c0=10.0)
    opts = CUBE.options()
    init, ref = CUBE.build(opts, ctx), CUBE.reference(opts, ctx)
    phys = Physics(dim=3, h=4 / 3 * init.dx, rho0=1.0, c0=10.0, mu=0.05)
    for viscous, expected in (("monaghan_gingold", mg), ("morris", morris)):
        rhs = evaluate(init.x, init.v, init.rho, init.m, phys, "gaussian", viscous)
        ratio = np.sum(init.m[:, None] * init.v * rhs.acc_viscous) / ref["dEk_dt_0"]
        assert ratio == pytest.approx(expected, abs=1e-3)


def test_regression_square_h_scaled_surface_values():
    """Regression guard, pinned from sphflow's own discrete sums at 6b10b9d (2026-12-12): h rho
    a_visc,y / mu at the top particle of the stretching square's axis, t = 0, h/dx = 4/3 (MG
    1.877, Morris 1.006, the same at L/dx = 20, 40, 80). The 1/h growth and its continuous form
    against the independent surface tensors are in test_free_surface_singularity.py."""
    hs = discrete_profiles(CASES / "stretch.yaml", [20, 40, 80]).h_surface.sel(component="normal")
    assert hs.sel(viscous="monaghan_gingold").mean() == pytest.approx(1.877, abs=1e-3)
    assert hs.sel(viscous="morris").mean() == pytest.approx(1.006, abs=1e-3)


def test_regression_continuous_value_at_the_top_row():
    """Regression guard, pinned from this quadrature at 6b10b9d (2026-12-12): h <div V>_y / mu of
    the continuous MG and Morris operators at d/h = 0.375 below the square's top edge (1.709,
    0.981: the values the docs print)."""
    ds = continuous_profiles("gaussian", 0.01, [0.5 - 0.375 * 0.01], mu=0.05)
    scaled = ds.div_V_continuous.isel(h=0, s=0) * 0.01 / 0.05
    assert float(scaled.sel(viscous="monaghan_gingold")) == pytest.approx(1.709, abs=5e-4)
    assert float(scaled.sel(viscous="morris")) == pytest.approx(0.981, abs=5e-4)


@pytest.mark.slow
def test_regression_cavity_re1000_with_density_diffusion(tmp_path):
    """Regression guard, pinned from sphflow's own output at 3a04f49 (2026-12-15), about 4 min:
    the cavity at Re = 1000 needs density diffusion (without it L/dx = 40 loses particles from
    t = 15 s and diverges at 24.5 s). With antuono, profiles averaged over 30-40 s deviate from
    Ghia by RMS 0.0644 / 0.0874 (tables I / II) at L/dx = 30 and 0.0491 / 0.0684 at 40 (order
    0.9): too coarse for Re = 1000 to validate anything. The bounds are the L/dx = 40 figures
    rounded up."""
    res = sphflow("run", CASES / "cavity.yaml", "--out", tmp_path, "--set", "fluid.nu=1.0e-3", "--set", "time.t_end=40.0",
                  "--set", "output.snapshot_every=1.0", "--set", "physics.density_diffusion=antuono",
                  "--set", "discretization.resolution=40", timeout=3600)
    assert res.returncode == 0, res.stderr
    with xr.open_dataset(res.stdout.strip().splitlines()[-1]) as ds:
        assert ds.attrs["status"] == "completed"
        d = ghia_deviation(ds, since=30.0)
    assert d["table_I_rms"] < 0.055 and d["table_II_rms"] < 0.075
