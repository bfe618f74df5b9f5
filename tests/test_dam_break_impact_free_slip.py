"""Free-slip dummy walls on the dam-break impact, and the wall handler's ``nonnegative_pressure``.

With free-slip walls (no viscous fluid-wall pairs) the impact case at H/dx 20 diverges at
T = t sqrt(g / H) = 5.27 (density band): a particle with no fluid neighbour runs up the far wall,
its density swings (968-1022 kg m-3 from frame to frame), the wall particles' extrapolated
pressure mirrors its own (Adami's eq. 27 from one fluid neighbour), and while it is rarefied both
terms of the pressure pair pull it into the wall; at the wall's top it is pulled in and sinks
through it (docs/validation/dam_break.md, "the wall defect"). Clamping the wall pressure at zero,
as DualSPHysics clamps its boundary density at rho0, removes the wall's pull; the particle's own
negative pressure still pulls, so particles still cross (strict xfail below).
"""
import math

import pytest

from sphflow_std.boundaries.dummy_wall import WallOptions, parameters, wall_pressure
from support import run_dataset

CASE = "cases/dam_break_impact.yaml"
T_SCALE = math.sqrt(0.6 / 9.81)  # t / T on the impact case (H = 0.6 m)
FREE_SLIP_CLAMPED = "physics.boundaries=[{name: dummy_wall, slip: free_slip, nonnegative_pressure: true}]"


def test_the_wall_pressure_is_clamped_at_zero_only_with_the_option():
    """sum_w = 2, sum_wp = -3, sum_rho_g_r = +1: Adami's extrapolation gives -1 Pa."""
    assert wall_pressure(2.0, -3.0, 1.0, parameters(WallOptions(), None)) == -1.0
    assert wall_pressure(2.0, -3.0, 1.0, parameters(WallOptions(nonnegative_pressure=True), None)) == 0.0
    assert wall_pressure(2.0, 5.0, 1.0, parameters(WallOptions(nonnegative_pressure=True), None)) == 3.0


@pytest.fixture(scope="module")
def free_slip20(tmp_path_factory):
    """The impact at H/dx 20 with free-slip, clamped walls to T = 6 (past the T = 5.27 where the
    unclamped run diverges: ``--set physics.boundaries=[{name: dummy_wall, slip: free_slip}]``
    exits 3 there, checked 2026-12-21)."""
    return run_dataset(tmp_path_factory.mktemp("free_slip"), CASE, "discretization.resolution=40",
                       "output.snapshots=false", f"time.t_end={6 * T_SCALE:.8f}", FREE_SLIP_CLAMPED)


@pytest.mark.validation
def test_free_slip_walls_with_a_nonnegative_wall_pressure_run_past_the_divergence(free_slip20):
    assert float(free_slip20.impact_time[-1]) == pytest.approx(6.0, abs=1e-6)


@pytest.mark.validation
@pytest.mark.xfail(strict=True, reason="known: lone particles bouncing on a free-slip wall still cross its surface "
                                       "(nothing damps their normal motion: no viscous fluid-wall pairs)")
def test_no_fluid_particle_crosses_a_free_slip_clamped_wall(free_slip20):
    assert int(free_slip20.particles_outside.max()) == 0
