"""Dummy walls (Adami, Hu & Adams 2012) and periodic axes through whole runs of the CLI.

The hydrostatic tank's exact answer is rest with p = rho0 g (H - y); the issue's acceptance
bounds (max |u| below 1% of sqrt(g H) over 10 sqrt(H/g), |p - rho0 g (H - y)| below 2% of
rho0 g H below the top two rows) are asserted at the CI resolution H/dx = 20 and, as a slow
test, at the case's 40. Measured: 0.54% and 0.55% at 20; see docs/walls.md for 40.
"""
import numpy as np
import pytest
import xarray as xr

from support import sphflow

TANK = "cases/hydrostatic_tank.yaml"
POISEUILLE = "cases/poiseuille.yaml"


def run(tmp_path, case, *sets):
    res = sphflow("run", case, "--out", tmp_path, *[a for s in sets for a in ("--set", s)])
    assert res.returncode == 0, res.stderr
    return xr.open_dataset(res.stdout.strip().splitlines()[-1])


def refused(tmp_path, case, *sets):
    """(stderr) of a case that must be refused as bad input: exit 2, one message, no traceback."""
    res = sphflow("run", case, "--out", tmp_path, *[a for s in sets for a in ("--set", s)])
    assert res.returncode == 2, (res.stdout, res.stderr)
    assert "Traceback" not in res.stderr and len(res.stderr.strip().splitlines()) == 1, res.stderr
    assert not list(tmp_path.glob("*.nc*"))
    return res.stderr


def check_tank(ds):
    assert ds.attrs["status"] == "completed"
    fluid = ds.particle_set.values == ds.particle_set.attrs["flag_meanings"].split().index("fluid")
    H, W, g, rho0 = 1.0, 2.0, 9.81, 1000.0
    x, v, p = ds.x.values[:, fluid], ds.v.values[:, fluid], ds.p.values[:, fluid]
    speed = np.sqrt((v**2).sum(-1)).max()
    assert speed < 0.01 * np.sqrt(g * H)
    assert x[..., 1].min() > 0.0 and x[..., 0].min() > 0.0 and x[..., 0].max() < W  # nothing through a wall
    below = x[0, :, 1] < H - 2 * float(ds.attrs["dx"])
    error = np.abs(p[-1] - rho0 * g * (H - x[-1, :, 1]))[below].max() / (rho0 * g * H)
    assert error < 0.02
    # the pressure_error diagnostic over all rows, the surface's included: exact at the start
    recorded = ds.pressure_error_max.values
    assert recorded[0] < 1e-12 and error <= recorded[-1] < 0.02


def test_hydrostatic_tank_stays_at_rest_with_hydrostatic_pressure(tmp_path):
    with run(tmp_path, TANK, "discretization.resolution=20") as ds:
        check_tank(ds)
        assert ds.attrs["n_fluid_particles"] == 800 and ds.attrs["n_particles"] > 800
        assert ds.particle_set.attrs["flag_meanings"] == "fluid wall"


@pytest.mark.slow
def test_hydrostatic_tank_at_the_case_resolution(tmp_path):
    with run(tmp_path, TANK) as ds:
        check_tank(ds)


def test_a_scene_with_walls_needs_a_wall_handler(tmp_path):
    err = refused(tmp_path, TANK, "physics.boundaries=[]", "discretization.resolution=20")
    assert "has walls" in err and "dummy_wall" in err


def test_walls_thinner_than_the_kernel_support_are_refused(tmp_path):
    err = refused(tmp_path, TANK, "scene.wall_layers=2", "discretization.resolution=20")
    assert "thinner than the kernel support" in err and "at least 4" in err


def test_a_period_that_is_not_the_scene_period_is_refused(tmp_path):
    err = refused(tmp_path, POISEUILLE, "physics.boundaries.1.period=[1.1e-3, null]")
    assert "period" in err and "0.0011" in err


def test_a_period_that_is_not_a_whole_number_of_spacings_is_refused(tmp_path):
    err = refused(tmp_path, POISEUILLE, "scene.length=1.025e-3", "physics.boundaries.1.period=[1.025e-3, null]")
    assert "whole number" in err


def test_a_period_too_short_for_the_kernel_is_refused(tmp_path):
    err = refused(tmp_path, POISEUILLE, "discretization.resolution=10")
    assert "shorter than three kernel supports" in err


def test_a_force_along_a_periodic_axis_needs_a_no_slip_wall(tmp_path):
    err = refused(tmp_path, POISEUILLE, "physics.boundaries.0.slip=free_slip")
    assert "accelerate forever" in err


def test_a_wall_moving_across_itself_is_refused():
    from sphflow.compose import compose
    from sphflow.config import CaseError, load_case
    from sphflow.plugin import SetState
    from sphflow.simulation import _check_walls

    model = compose(load_case(POISEUILLE))
    x = np.zeros((3, 2))
    normal = np.tile([0.0, 1.0], (3, 1))
    _check_walls({"lid": SetState("wall", x, np.tile([1e-3, 0.0], (3, 1)), np.ones(3), np.ones(3), normal)}, model)
    with pytest.raises(CaseError, match="not tangent"):
        _check_walls({"lid": SetState("wall", x, np.tile([1e-3, 1e-4], (3, 1)), np.ones(3), np.ones(3), normal)},
                     model)
