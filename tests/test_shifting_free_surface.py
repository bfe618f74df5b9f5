"""Particle shifting at a free surface (physics.shifting: {name: fickian, free_surface: true}):
the surface particles (kernel sum below FREE_SURFACE_SUM) stay in place, those within the kernel
support of them shift only along it; a still surface stays still, the rotating patch keeps its
exact energy decay, the patches keep their volume and centroid, and the shifts are a term of the
energy budget that closes it.
"""
from functools import lru_cache

import numpy as np
import pytest
import xarray as xr

from sphflow.energy.budget import budget
from sphflow.model.compose import compose
from sphflow.case.load import load_case
from sphflow.loop.shifting import FREE_SURFACE_SUM
from sphflow.run.simulation import Simulation
from support import sphflow
from test_walls import refused

FS = {"name": "fickian", "free_surface": True}
FS_SET = "physics.shifting={name: fickian, free_surface: true}"
STRETCH, ROTATING, TANK, TG = ("cases/stretch.yaml", "cases/rotating_patch.yaml", "cases/hydrostatic_tank.yaml",
                               "cases/taylor_green.yaml")


def simulation(case, shifting=FS, **sets):
    return Simulation(compose(load_case(case, {"physics.shifting": shifting, **sets})))


def test_surface_particles_stay_and_their_neighbours_shift_only_along_the_surface():
    """The stretching square at L/dx = 20 with every particle moved by up to 0.1 dx at random:
    the surface the pass finds is the lattice's outer row (76 particles, kernel sums 0.51-0.71
    against 0.91 one row in, sphflow/loop/shifting.py), their shifts are exactly 0, and the shifts
    in the band (the particles closer than the kernel's support 3h to one of them, 202 here)
    have no component along the normal n = -grad C / |grad C| beyond round-off."""
    sim = simulation(STRETCH, **{"discretization.resolution": 20})
    P, sh, dx = sim.particles, sim.shifter, sim.model.dx
    outer = np.abs(P.x[P.fluid]).max(axis=1) > 0.5 - dx
    P.x[P.fluid] += np.random.default_rng(3).uniform(-0.1, 0.1, P.x[P.fluid].shape) * dx
    dr = sh.displacement(P.x, P.v, P.rho, P.m, 2e-3)
    zone = sh.zone
    x = P.x[P.fluid]
    gap = np.sqrt(((x[:, None, :] - x[None, outer, :]) ** 2).sum(axis=2)).min(axis=1)
    assert np.array_equal(zone == 2, outer)
    assert np.array_equal(zone == 1, ~outer & (gap < sim.model.kernel.plugin.support * sim.model.h))
    assert np.all(dr[zone == 2] == 0.0)
    band = zone == 1
    size = np.sqrt((dr[band] ** 2).sum(axis=1))
    assert np.all(size > 0.0)
    assert np.all(np.abs((dr[band] * sh.normal[band]).sum(axis=1)) <= 1e-12 * size)
    assert np.all(np.abs((sh.normal[band] ** 2).sum(axis=1) - 1.0) < 1e-12)


def test_without_the_option_a_free_surface_is_refused_and_the_message_names_it(tmp_path):
    err = refused(tmp_path, STRETCH, "physics.shifting=fickian", "discretization.resolution=10")
    assert f"kernel sum below {FREE_SURFACE_SUM}" in err and "free_surface: true" in err


def test_snapshots_and_vtk_carry_the_detected_surface(tmp_path):
    """A run with snapshots records ``free_surface`` per frame (0 inside, 1 near, 2 on the
    surface: the outer row of the 10 x 10 lattice at t = 0), and ``export --vtk`` writes it."""
    res = sphflow("run", STRETCH, "--out", tmp_path, "--set", FS_SET, "--set", "discretization.resolution=10",
                  "--set", "time.t_end=0.05", "--set", "output.snapshots=true")
    assert res.returncode == 0, res.stderr
    with xr.open_dataset(tmp_path / "stretch.nc") as ds:
        flag = ds["free_surface"]
        assert flag.attrs["flag_meanings"] == "inside near_surface on_surface"
        assert np.count_nonzero(flag.values[0] == 2) == 36 and set(np.unique(flag.values)) <= {0, 1, 2}
    res = sphflow("export", tmp_path / "stretch.nc", "--vtk", tmp_path / "vtk")
    assert res.returncode == 0, res.stderr
    assert b"free_surface" in sorted((tmp_path / "vtk").glob("*.vtu"))[-1].read_bytes()


@lru_cache(maxsize=None)
def history(case: str, shifted: bool, resolution: int, t_end: float) -> dict[str, np.ndarray]:
    """Per frame of an in-process run: t, E_k, the exact E_k (NaN without one), the fluid's
    volume sum m/rho, its volume centroid, max |u| and the largest vertical displacement of the
    particles that start in the top row (the tank's surface)."""
    sim = simulation(case, FS if shifted else None, **{"discretization.resolution": resolution,
                                                       "time.t_end": t_end})
    P, dx = sim.particles, sim.model.dx
    y0 = P.x[P.fluid, -1].copy()
    top = y0 > y0.max() - 0.5 * dx
    rows = []

    def on_frame(frame, index):
        vol = frame.m / frame.rho
        exact = frame.reference_at(frame.t)["kinetic_energy"] if frame.reference_at else np.nan
        rise = frame.x[:, -1] - y0[P.pid[P.fluid]]
        rows.append([frame.t, frame.kinetic_energy(), exact, vol.sum(), *(vol @ frame.x / vol.sum()),
                     np.sqrt((frame.v**2).sum(axis=1)).max(), np.abs(rise[top[P.pid[P.fluid]]]).max()])

    assert sim.run(on_frame).status == "completed"
    a = np.array(rows)
    dim = sim.model.dim
    return {"t": a[:, 0], "ek": a[:, 1], "exact": a[:, 2], "volume": a[:, 3], "centroid": a[:, 4:4 + dim],
            "speed": a[:, 4 + dim], "rise": a[:, 5 + dim]}


def relative_error(h):
    return h["ek"] / h["exact"] - 1.0


@pytest.mark.validation
def test_a_still_free_surface_stays_flat_and_at_rest():
    """The hydrostatic tank (exact answer: rest, a flat surface at y = H) at H/dx = 10 to t = 1 s.
    Measured without / with shifting: the top row's largest vertical displacement 0.1027 /
    0.1023 dx (the start-up compression of the column under gravity, the same in both), max |u|
    over the run 3.866e-2 / 3.869e-2 m/s (1.2% of sqrt(g H), the start-up's acoustic transient),
    at t = 1 s 1.18e-2 / 1.15e-2. Bounds: shifting changes neither by more than 1% (0.4% and
    0.1% measured), and the surface stays within 0.15 dx of y = H."""
    still, shifted = history(TANK, False, 10, 1.0), history(TANK, True, 10, 1.0)
    dx = 0.1
    assert abs(shifted["rise"].max() / still["rise"].max() - 1.0) < 0.01
    assert abs(shifted["speed"].max() / still["speed"].max() - 1.0) < 0.01
    assert shifted["rise"].max() < 0.15 * dx and shifted["speed"][-1] <= still["speed"][-1] * 1.01


def relative_error(h):
    return h["ek"] / h["exact"] - 1.0


@pytest.mark.validation
def test_the_rotating_patch_keeps_its_exact_energy_decay():
    """The rotating patch against its exact E_k (Colagrossi et al. 2011 test A, the scene's
    reference) at R/dx = 10 to t = 5 s. Measured largest |E_k error| over the frames 0.00217
    without shifting and 0.00217 with it (at 5 s: -0.0012 and +0.0006); at R/dx = 20 0.00143 and
    0.00238 (shifting's change of the error halves, 0.0018 to 0.00095: first order). Bound:
    0.003, the largest of the four rounded up."""
    for shifted in (False, True):
        assert np.abs(relative_error(history(ROTATING, shifted, 10, 5.0))).max() < 0.003


@pytest.mark.validation
@pytest.mark.parametrize("case, resolution, t_end, size", [(STRETCH, 10, 1.0, 1.0), (STRETCH, 20, 1.0, 1.0),
                                                           (ROTATING, 10, 5.0, 1.0)])
def test_the_patch_keeps_its_volume_and_centroid(case, resolution, t_end, size):
    """sum m/rho and the volume centroid. Measured largest relative change of the volume without /
    with shifting: stretching square (to t A0 = 1) 1.16e-3 / 1.04e-3 at L/dx = 10, 1.11e-3 /
    1.15e-3 at 20; rotating patch (to 5 s) 1.58e-4 / 1.58e-4 at R/dx = 10, 5.1e-5 / 5.9e-5 at 20:
    the weak compressibility's, shifting changes it by at most 16%. Centroid drift with shifting
    (none without, by symmetry, below 1e-6): 2.5e-12 and 2.7e-4 L (at L/dx = 20 the surface test
    flips on one tip particle at t A0 = 1, breaking the mirror symmetry), 5.1e-4 and 3.6e-4 R (the
    zones break the pair antisymmetry that keeps sum V dr = 0 inside). Bounds: the volume change
    within 1.5 times the unshifted one, the drift below 1e-3 of the patch's size."""
    still, shifted = history(case, False, resolution, t_end), history(case, True, resolution, t_end)
    change = {name: np.abs(h["volume"] / h["volume"][0] - 1.0).max() for name, h in (("still", still),
                                                                                    ("shifted", shifted))}
    assert change["shifted"] <= 1.5 * change["still"]
    assert np.abs(shifted["centroid"] - shifted["centroid"][0]).max() < 1e-3 * size


def budget_of(tmp_path, case, shifting, resolution, t_end):
    res = sphflow("run", case, "--out", tmp_path / ("unshifted" if shifting == "none" else "shifted"), "--set",
                  "output.diagnostics=[energy, energy_budget, energy_rates]", "--set", f"physics.shifting={shifting}",
                  "--set", f"discretization.resolution={resolution}", "--set", f"time.t_end={t_end}")
    assert res.returncode == 0, res.stderr
    with xr.open_dataset(res.stdout.strip().splitlines()[-1]) as ds:
        b = budget(ds)
    shifts = [line.value for line in b.terms if line.label.startswith("particle shifting")]
    return b.residual / b.scale, (shifts[0] / b.scale if shifts else 0.0)


@pytest.mark.validation
@pytest.mark.parametrize("case, shifting, t_end", [(STRETCH, "{name: fickian, free_surface: true}", 0.5),
                                                   (TG, "fickian", 0.3)])
def test_a_shifted_run_closes_its_energy_budget_as_an_unshifted_one_does(tmp_path, case, shifting, t_end):
    """The shifts' change of E_k + E_el (velocity and density corrections) is a term of the
    budget. Measured at L/dx = 20 (share of the largest flow): the stretching square to 0.5 s
    with free-surface shifting, residual 1.06e-7 beside the shifts' 7.6e-4, unshifted 9.2e-8;
    the Taylor-Green vortex to 0.3 s, 4.2e-7 beside 6.9e-3, unshifted 2.2e-6 (before the term
    the shifted residual was the shifts' whole share). Bounds: the shifted residual within twice
    the unshifted one, and the shifts' term a hundred times the residual."""
    shifted, moved = budget_of(tmp_path, case, shifting, 20, t_end)
    unshifted, _ = budget_of(tmp_path, case, "none", 20, t_end)
    assert abs(shifted) <= 2.0 * abs(unshifted)
    assert abs(moved) > 100.0 * abs(shifted)
