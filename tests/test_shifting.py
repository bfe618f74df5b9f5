"""Particle shifting (physics.shifting: fickian): what one pass does to an arrangement, that walls
stay put, that a free surface is refused, that a resumed run is bit-identical, and that it holds
the Taylor-Green decay the unshifted lattice loses (against the exact e^{2bt}).
"""
import signal
import subprocess

import numpy as np
import pytest
import xarray as xr

from sphflow.model.compose import compose
from sphflow.case.load import load_case
from sphflow.run.simulation import Simulation
from support import SPHFLOW, signal_after_frames, sphflow
from test_walls import refused

TG = "cases/taylor_green.yaml"


def simulation(case, **sets):
    return Simulation(compose(load_case(case, {"physics.shifting": "fickian", **sets})))


def disorder(sim, amplitude, seed=1):
    """Every fluid particle moved by up to ``amplitude`` dx along each axis, at random."""
    P = sim.particles
    rng = np.random.default_rng(seed)
    P.x[P.fluid] += rng.uniform(-amplitude, amplitude, P.x[P.fluid].shape) * sim.model.dx


def test_a_uniform_periodic_lattice_stays_in_place():
    """On the periodic lattice grad C cancels pair by pair: the shifts are round-off of sums of
    about 50 terms, measured 1.3e-16 dx (one ulp of the coordinates near 0)."""
    sim = simulation(TG, **{"discretization.resolution": 20})
    P, dx = sim.particles, sim.model.dx
    dr = sim.shifter.displacement(P.x, P.v, P.rho, P.m, 1e-3)
    assert np.abs(dr).max() < 1e-15 * dx


def test_shifting_takes_a_disordered_lattice_towards_uniformity():
    """A periodic lattice with every particle moved by up to 0.15 dx: 40 passes at D = 8 h dt
    (max |u| = 1 m/s, dt = 2 ms) take the spread of the kernel sums from 0.027 to 0.0014 and the
    largest shift (D |grad C|, D fixed) from 0.1 dx (the cap) to 0.0036 dx (measured); the
    bounds are a tenth of the starting values."""
    sim = simulation(TG, **{"discretization.resolution": 20})
    disorder(sim, 0.15)
    P, sh, dx = sim.particles, sim.shifter, sim.model.dx
    first = np.sqrt((sh.displacement(P.x, P.v, P.rho, P.m, 2e-3) ** 2).sum(axis=1)).max()
    spread = sh.conc.std()
    for _ in range(40):
        sh(P.x, P.v, P.rho, P.m, 2e-3)
        sim.wrap()
    last = np.sqrt((sh.displacement(P.x, P.v, P.rho, P.m, 2e-3) ** 2).sum(axis=1)).max()
    assert first > 0.02 * dx and spread > 0.02
    assert last < 0.1 * first and sh.conc.std() < 0.1 * spread


def test_a_pass_conserves_mass_and_the_volume_centroid_and_without_correction_leaves_u_and_rho():
    """Masses are never touched. With a uniform D (speed: maximum) and no shift at its cap
    (max_shift 0.5 dx here; the largest is 0.104 dx) the pair terms are antisymmetric, so
    sum_i V_i dr_i = 0 (measured 1.2e-19 against sum_i V_i |dr_i| = 1.3e-3; at the default cap
    of 0.1 dx it is 4e-7); with correct: false a pass moves positions only, so momentum and E_k
    stay exactly."""
    law = {"name": "fickian", "correct": False, "max_shift": 0.5}
    sim = simulation(TG, **{"discretization.resolution": 20, "physics.shifting": law})
    disorder(sim, 0.15)
    P = sim.particles
    m, v, rho = P.m.copy(), P.v.copy(), P.rho.copy()
    dr = sim.shifter.displacement(P.x, P.v, P.rho, P.m, 2e-3)
    vdr = (P.m / P.rho)[:, None] * dr
    assert np.all(np.abs(vdr.sum(axis=0)) < 1e-12 * np.abs(vdr).sum(axis=0))
    sim.shifter(P.x, P.v, P.rho, P.m, 2e-3)
    assert np.array_equal(P.m, m) and np.array_equal(P.v, v) and np.array_equal(P.rho, rho)


def test_walls_never_move_and_fluid_next_to_them_does():
    """The Poiseuille channel (dummy walls, periodic along x), disordered, with the fluid given
    1 m/s so that D = 8 h^2 / 100 (the channel starts at rest, where D = 0)."""
    sim = simulation("cases/poiseuille.yaml", **{"discretization.resolution": 15})
    disorder(sim, 0.1)
    P = sim.particles
    P.v[P.fluid, 0] = 1.0
    walls = slice(P.n_fluid, P.n)
    before = P.x.copy()
    sim.shifter(P.x, P.v, P.rho, P.m, 0.01 * sim.model.h)
    assert P.n > P.n_fluid and np.array_equal(P.x[walls], before[walls])
    moved = np.sqrt(((P.x - before)[: P.n_fluid] ** 2).sum(axis=1))
    assert np.count_nonzero(moved > 1e-4 * sim.model.dx) > 0.9 * P.n_fluid


def test_a_free_surface_is_refused(tmp_path):
    err = refused(tmp_path, "cases/stretch.yaml", "physics.shifting=fickian", "discretization.resolution=20")
    assert "does not treat a free surface" in err and "kernel sum below 0.8" in err


def test_an_unknown_option_is_refused(tmp_path):
    err = refused(tmp_path, TG, "physics.shifting={name: fickian, speed: fastest}")
    assert "physics.shifting" in err


def _tg_args(out, *extra):
    return [str(SPHFLOW), "run", TG, "--out", str(out), "--set", "discretization.resolution=20", "--set",
            "time.t_end=0.3", "--set", "output.every=0.01", "--set", "physics.shifting=fickian", *extra]


@pytest.mark.parametrize("integrator", ["rk4", "kick_drift_kick"])
def test_a_shifted_run_resumes_bit_for_bit(tmp_path, monkeypatch, integrator):
    """Killed after 5 frames and resumed from its last checkpoint, a shifted run ends with the
    uninterrupted dataset to the last bit; kick_drift_kick, whose slopes a shift makes stale,
    resets them after every shift (one more right-hand side a step)."""
    monkeypatch.setenv("HDF5_USE_FILE_LOCKING", "FALSE")
    extra = ("--set", f"time.integrator={integrator}")
    full = subprocess.run(_tg_args(tmp_path / "full", *extra), capture_output=True, text=True, timeout=300)
    assert full.returncode == 0, full.stderr
    signal_after_frames(_tg_args(tmp_path / "cut", *extra), tmp_path / "cut" / "taylor_green.nc.part", 5,
                        signal.SIGKILL)
    resumed = subprocess.run(_tg_args(tmp_path / "cut", *extra, "--resume"), capture_output=True, text=True,
                             timeout=300)
    assert resumed.returncode == 0, resumed.stderr
    with xr.open_dataset(tmp_path / "full" / "taylor_green.nc") as a, \
            xr.open_dataset(tmp_path / "cut" / "taylor_green.nc") as b:
        assert b.attrs["status"] == "completed" and a.sizes["time"] == b.sizes["time"] == 31
        xr.testing.assert_identical(a.drop_attrs(), b.drop_attrs())
        assert a.attrs["rhs_evaluations"] == b.attrs["rhs_evaluations"]
        if integrator == "kick_drift_kick":
            assert a.attrs["rhs_evaluations"] == 2 * a.attrs["steps"] + 31


def test_shifting_holds_the_taylor_green_decay_that_the_lattice_loses(tmp_path):
    """E_k against the exact E_0 e^{2bt} at t = 0.4 s, L/dx = 20 (MG, h/dx = 4/3). Measured with
    the default shifting at L/dx = 20, 25, 30, 40: |E_k error| at 0.3-0.5 s at most 0.028 (L/dx =
    30); without it at least 0.27 at every resolution (the disorder of the lattice start). The
    bounds are those extremes: 0.03 and 0.25."""
    errors = {}
    for shifting in ("none", "fickian"):
        res = sphflow("run", TG, "--out", tmp_path / shifting, "--set", "discretization.resolution=20", "--set",
                      "time.t_end=0.4", "--set", "output.every=0.1", "--set", f"physics.shifting={shifting}")
        assert res.returncode == 0, res.stderr
        with xr.open_dataset(res.stdout.strip().splitlines()[-1]) as ds:
            errors[shifting] = float(ds.kinetic_energy_error[-1])
    assert abs(errors["fickian"]) < 0.03 and errors["none"] < -0.25, errors


@pytest.mark.slow
def test_shifting_holds_the_decay_to_one_second_at_the_report_resolution(tmp_path):
    """MG, L/dx = 50, t = 1 s (E_k down to 21% of its start): measured E_k error +0.0132 and L2
    velocity error 0.0100 with frames every 0.05 s (unshifted -0.91 and 0.73), +0.0151 and 0.0102
    with frames every 0.25 s (the step schedule alone moves E_k by 0.002); at L/dx = 100 +0.0133
    and 0.0076. The bounds are the larger L/dx = 50 values plus their change to L/dx = 100 and the
    schedule's spread, rounded up: 0.02 and 0.0125."""
    res = sphflow("run", TG, "--out", tmp_path, "--set", "physics.shifting=fickian", "--set", "output.every=0.25")
    assert res.returncode == 0, res.stderr
    with xr.open_dataset(res.stdout.strip().splitlines()[-1]) as ds:
        assert abs(float(ds.kinetic_energy_error[-1])) < 0.02
        assert float(ds.velocity_error_l2[-1]) < 0.0125
