"""The 3D dam break against the experiments and against its own plane computation, at a reduced
size: cases/dam_break_3d.yaml (a slab periodic along z) at L/dx = 10 (the case ships 20), 14
spacings deep (the thinnest period the neighbour search takes), to T = 1.2, and the plane case
at the same L/dx and tank; 20-35 s of CPU on one core together (42 s wall at load 5).

A slab periodic along z holds a plane flow: the same column in every spanwise cell, nothing to
drive a spanwise motion. So the 3D path (walls in 3D, the periodic seam along z, the 3D kernel,
gravity with three components) must give the plane front up to the kernel's sampling in 3D,
and the experiments' front as the plane case does. Tolerances, from measured spreads
(2026-12-21, one numba thread):
- the experiments' own spread at T (the largest |Z_series / Z_mean - 1|, 1.8-3.8% at T = 1);
- the discretisation's: RESOLUTION_CHANGE, the largest change of the slab's Z from L/dx 10 to
  20 at T = 1-1.2 relative to the experiments' mean: 4.4% / 4.8% / 5.0% at T = 1 / 1.1 / 1.2;
- the slab against the plane: PLANE_GAP, the largest gap measured at either resolution. It does
  not shrink with resolution (the 3D and 2D kernel sums differ at the same h/dx): the slab's
  front is ahead of the plane's by 0.6-0.7% of the mean at T = 1-1.2 at L/dx 10 and 20, by up
  to 1.1% over T = 1-3.2 at 20; the column height differs by 0.25% at L/dx 10, up to 1.5% at 20.
Measured at L/dx 10: the slab's front +0.7% / +1.3% / +2.0% against the experiments' mean at
T = 1 / 1.1 / 1.2, the plane's +0.1% / +0.7% / +1.3%.
"""
import numpy as np
import pytest
import xarray as xr

from sphflow.io.output import snapshots

from support import run_dataset
from test_dam_break_run import experiments_spread

SLAB = ("discretization.resolution=10", "scene.depth=0.2044", "physics.boundaries.1.period=[0.0, 0.0, 0.2044]",
        "time.t_end=0.103516164", "output.snapshot_every=0.103516164")  # T = 1.2, a snapshot at the end
PLANE = ("discretization.resolution=10", "scene.tank_height=0.292", "time.t_end=0.103516164", "output.snapshots=false")
SPANWISE = 1e-12  # of the largest in-plane speed
RESOLUTION_CHANGE = 0.0504  # largest |Z(20) - Z(10)| / Z_mean of the slab at T = 1-1.2
PLANE_GAP = {"front": 0.0113, "height": 0.0152}  # largest |slab - plane| measured at L/dx 10 and 20


@pytest.fixture(scope="module")
def slab(tmp_path_factory):
    return run_dataset(tmp_path_factory.mktemp("slab"), "cases/dam_break_3d.yaml", *SLAB)


@pytest.fixture(scope="module")
def plane(tmp_path_factory):
    return run_dataset(tmp_path_factory.mktemp("plane"), "cases/dam_break.yaml", *PLANE)


def compared(ds: xr.Dataset):
    keep = np.isfinite(ds.surge_front_error.values)
    return ds.surge_time.values[keep], ds.surge_front.values[keep], ds.surge_front_error.values[keep]


@pytest.mark.validation
def test_the_slab_front_follows_the_experiments_within_their_spread_and_the_resolution_change(slab):
    T, _, error = compared(slab)
    assert T.min() == pytest.approx(1.0, abs=1e-6) and T.max() == pytest.approx(1.2, abs=1e-6)
    tolerance = np.array([experiments_spread(t) for t in T]) + RESOLUTION_CHANGE
    assert np.all(np.abs(error) <= tolerance), list(zip(T, error, tolerance))


@pytest.mark.validation
def test_the_periodic_slab_gives_the_plane_front_and_column_height(slab, plane):
    T3, Z3, error3 = compared(slab)
    T2, Z2, _ = compared(plane)
    assert np.allclose(T3, T2)
    mean = Z3 / (1.0 + error3)  # the experiments' mean at T
    assert np.all(np.abs(Z3 - Z2) / mean <= PLANE_GAP["front"]), list(zip(T3, Z3, Z2))
    height3, height2 = slab.column_height.values, plane.column_height.values
    assert np.all(np.abs(height3 / height2 - 1.0) <= PLANE_GAP["height"]), list(zip(height3, height2))


@pytest.mark.validation
def test_no_fluid_particle_crosses_a_wall_surface_of_the_slab(slab):
    assert int(slab.particles_outside.max()) == 0 and float(slab.wall_penetration.max()) == 0.0


@pytest.mark.validation
def test_the_slab_stays_a_plane_flow(slab):
    """Nothing drives a spanwise motion: the particles' spanwise speeds stay at round-off against
    the flow's largest speed (measured: 3.4e-15 of max |u| = 1.41 m/s at T = 1.2; the bound is
    about 4500 double-precision epsilons, room for the round-off to grow, none for a spanwise force).
    The round-off does grow once the surge hits the far wall: 1.2e-4 at T = 3.3 at L/dx 20."""
    v = snapshots(slab).v.isel(snapshot_time=-1).values
    speed = np.abs(v[:, :2]).max()
    assert speed > 1.0  # the column has collapsed into a surge
    assert np.abs(v[:, 2]).max() <= SPANWISE * speed, np.abs(v[:, 2]).max() / speed
