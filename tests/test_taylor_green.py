"""Taylor-Green vortex in the periodic unit box at Re = 100 (issue 14), against the exact
solution (taylor_green_reference.TaylorGreenVortex) and the operators' lattice factors.

At t = 0 the particles sit on the square lattice and carry the exact field, so the viscous
power P_V is the exact dE_k/dt times the operator's factor on the infinite lattice
(lattice_sums.taylor_green_factor: MG 1.0491, its anisotropy for this mode; Morris 0.9908, its
eps = 0.01), up to the kernel's smoothing of the mode, O((k h)^2) at fixed h/dx. Measured
(P_V / exact - 1 at L/dx = 25, 50, 100): MG +0.03102, +0.04456, +0.04798, order 1.98, Richardson
limit +0.04915 against +0.04913; Morris -0.03638, -0.01607, -0.01091, order 1.98, limit
-0.00915 against -0.00918. What happens after t = 0 (the lattice disorders) is measured in
docs/validation-walls.md (the slow test checks that h/dx = 2 delays it).
"""
import math

import pytest
import xarray as xr

from lattice_sums import taylor_green_factor
from support import sphflow
from test_walls import refused

CASE = "cases/taylor_green.yaml"


def initial_power_error(tmp_path, viscous, resolution):
    res = sphflow("run", CASE, "--out", tmp_path / f"{viscous}_{resolution}", "--set", f"physics.viscous={viscous}",
                  "--set", f"discretization.resolution={resolution}", "--set", "time.t_end=0.001",
                  "--set", "output.every=0.001")
    assert res.returncode == 0, res.stderr
    with xr.open_dataset(res.stdout.strip().splitlines()[-1]) as ds:
        lattice_sum = float(ds.kinetic_energy[0] / ds.kinetic_energy_exact[0]) - 1.0
        assert lattice_sum == pytest.approx(0.0, abs=1e-12)  # exact (kinetic_energy_error is 0 at t = 0 by definition)
        return float(ds.viscous_power_error[0])


@pytest.mark.parametrize("viscous", ["monaghan_gingold", "morris"])
def test_initial_viscous_power_converges_to_the_lattice_factor(tmp_path, viscous):
    e25, e50, e100 = (initial_power_error(tmp_path, viscous, r) for r in (25, 50, 100))
    order = math.log2((e25 - e50) / (e50 - e100))
    assert order == pytest.approx(2.0, abs=0.1)  # measured 1.98 for both
    correction = (e100 - e50) / 3.0
    # the second-order extrapolation leaves the next term, about a quarter of its own correction
    assert e100 + correction == pytest.approx(taylor_green_factor(viscous) - 1.0, abs=0.25 * abs(correction))


def test_gravity_along_a_periodic_axis_without_walls_is_refused(tmp_path):
    err = refused(tmp_path, CASE, "physics.forces=[{name: gravity, g: [1.0, 0.0]}]", "discretization.resolution=25")
    assert "accelerate forever" in err and "along the periodic axis x" in err


@pytest.mark.slow
def test_more_neighbours_hold_the_decay_until_the_disorder(tmp_path):
    """At h/dx = 2 (L/dx = 50) E_k stays within 0.0063 of exact to t = 0.2 s and the velocity
    within 0.030 (L2); at h/dx = 4/3 the lattice has disordered by then (E_k error -0.135,
    velocity 0.26 at every resolution). The bounds are those figures rounded up."""
    res = sphflow("run", CASE, "--out", tmp_path, "--set", "discretization.h_over_dx=2.0", "--set", "time.t_end=0.2",
                  "--set", "physics.shifting=none")  # the case ships shifting; this is the unshifted lattice
    assert res.returncode == 0, res.stderr
    with xr.open_dataset(res.stdout.strip().splitlines()[-1]) as ds:
        assert abs(ds.kinetic_energy_error).max() < 0.01
        assert float(ds.velocity_error_l2[-1]) < 0.04
