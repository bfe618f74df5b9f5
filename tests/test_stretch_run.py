"""The stretching square run to t A0 = 1 through the CLI, against the independent check of
PHYSICS.md 5.4 (a minimal WCSPH code: RK4, c0 = 10 A0 L, CFL 0.5, delta = 0.1 Molteni-Colagrossi),
and its gap to the independent continuum solution (docs/data/stretch_continuum.nc, Taylor-Hood
FEM, error 4e-7), which the `reference` diagnostic records as kinetic_energy_error.

The gap is not small: MG at h/dx = 4/3 keeps about 20% less E_k than the continuum at t A0 = 1
even at L/dx = 320 (docs/validation.md, table 1). So the asserted quantity is the measured gap
(sphflow's own output, documented as such), and its tolerance is a tenth of the change one
halving of dx makes: the gap (E_k/E_k0) / (E_k/E_k0)_continuum - 1 at t A0 = 1, default case
(delta-SPH off), measured 2026-12-20: -0.32001 (L/dx 20), -0.26537 (40), -0.23123 (80); changes
+0.0546 and +0.0341 (ratio 1.60, order 0.68). (Before the gap counted each side over its own
E_k(0) they were E_k/E_k,exact - 1 = -0.32141, -0.26551, -0.23101, at 91dc825.) A change of the scheme that
moves sphflow towards or away from the continuum by a tenth of a halving of dx (0.0035) fails.
"""
import numpy as np
import pytest
import xarray as xr

from support import sphflow

CASE = "cases/stretch.yaml"
# E_k/E_k0 at t A0 = 0.1, 0.25, 0.5, 0.75, 1 of the independent runs at L/dx = 40, delta = 0.1
INDEPENDENT = {
    "monaghan_gingold": [0.785, 0.556, 0.333, 0.215, 0.148],
    "morris": [0.891, 0.755, 0.592, 0.493, 0.435],
}
TIMES = [0.1, 0.25, 0.5, 0.75, 1.0]
GAP = {20: -0.32001, 40: -0.26537, 80: -0.23123}  # kinetic_energy_error at t A0 = 1 (module docstring)
GAP_TOLERANCE = 0.1 * (GAP[80] - GAP[40])


def run(tmp_path, *sets):
    res = sphflow("run", CASE, "--out", tmp_path, *[a for s in sets for a in ("--set", s)])
    assert res.returncode == 0, res.stderr
    path = res.stdout.strip().splitlines()[-1]
    return xr.open_dataset(path)


@pytest.mark.parametrize("viscous", ["monaghan_gingold", "morris"])
def test_energy_history_matches_independent_code(tmp_path, viscous):
    """Same scheme, same resolution: E_k/E_k0 agrees to 1e-3, one unit of the independent
    table's last printed digit: its rounding accounts for 5e-4; measured here up to 5.5e-4
    (MG 0.785/0.556/0.333/0.215/0.148 against 0.78478/0.55548/0.33284/0.21450/0.14765). The
    dt choice is not the rest (ours limits dt by h/(c0 + |u|max), the check by h/c0: run with
    the check's dt, E_k changes by 1e-7); the table gives no further digits to resolve it. A 1%
    change of E_k (1.5e-3 at t = 1 for MG) fails."""
    with run(tmp_path, "discretization.resolution=40", f"physics.viscous={viscous}",
             "physics.density_diffusion=molteni_colagrossi", "output.every=0.05") as ds:
        assert ds.attrs["status"] == "completed"
        ek = ds.kinetic_energy / ds.kinetic_energy[0]
        np.testing.assert_allclose(ek.sel(time=TIMES, method="nearest"), INDEPENDENT[viscous], atol=1e-3)
        assert (np.diff(ds.kinetic_energy) < 0).all()
        for name in ("dEk_dt", "viscous_power", "dissipation_2muDD", "dissipation_mu_gradu2"):
            assert np.isfinite(ds[name]).all() and ds[name].attrs["units"] == "W m-1"
        for key in ("wall_time_s", "rhs_evaluations", "n_particles", "case"):
            assert key in ds.attrs
        assert ds.attrs["n_particles"] == 1600


def test_mg_dissipates_more_than_morris(tmp_path):
    """The paper's point: Morris underestimates the dissipation; the E_k(1) gap is ~0.28 E_k0."""
    ek1 = {}
    for viscous in ("monaghan_gingold", "morris"):
        with run(tmp_path / viscous, "discretization.resolution=20", f"physics.viscous={viscous}") as ds:
            ek1[viscous] = float(ds.kinetic_energy[-1] / ds.kinetic_energy[0])
    assert ek1["morris"] - ek1["monaghan_gingold"] > 0.2


def continuum_gap(tmp_path, resolution):
    """kinetic_energy_error at t A0 = 1 of the default case at one resolution."""
    with run(tmp_path / str(resolution), f"discretization.resolution={resolution}") as ds:
        assert ds.attrs["status"] == "completed" and ds.kinetic_energy_error.attrs["error_of"]
        assert float(ds.time[-1]) == pytest.approx(1.0)
        return float(ds.kinetic_energy_error[-1])


@pytest.mark.validation
def test_gap_to_the_continuum_and_its_fall_with_resolution(tmp_path):
    """L/dx = 20 and 40 (2 + 11 s on a quiet core): the measured gap at 40 and its change from 20
    (+0.0546), each within a tenth of a halving of dx (module docstring)."""
    coarse, fine = continuum_gap(tmp_path, 20), continuum_gap(tmp_path, 40)
    assert fine == pytest.approx(GAP[40], abs=GAP_TOLERANCE)
    assert fine - coarse == pytest.approx(GAP[40] - GAP[20], abs=GAP_TOLERANCE)


@pytest.mark.slow
def test_gap_to_the_continuum_at_20_40_80(tmp_path):
    """L/dx = 20, 40, 80 (about 90 s on a quiet core): each gap as measured (the module
    docstring), so the fall towards the continuum at order 0.7 is held at three resolutions."""
    gaps = [continuum_gap(tmp_path, r) for r in (20, 40, 80)]
    np.testing.assert_allclose(gaps, [GAP[20], GAP[40], GAP[80]], atol=GAP_TOLERANCE)


@pytest.mark.slow
def test_default_case_is_stable_and_converges_from_20_to_160(tmp_path):
    """Default settings (delta-SPH off) at L/dx = 20, 40, 80, 160: every run completes with E_k
    decreasing; E_k(1) rises monotonically with resolution towards the delta = 0.1 value 0.148
    (first-order convergence of the fixed-h/dx scheme); at L/dx = 80 the history matches the
    independent delta = 0 run of PHYSICS.md 5.4 (0.784 / 0.553 / 0.330 / 0.211 / 0.142)."""
    ek1 = []
    for resolution in (20, 40, 80, 160):
        with run(tmp_path / str(resolution), f"discretization.resolution={resolution}", "output.every=0.05") as ds:
            assert ds.attrs["status"] == "completed"
            assert (np.diff(ds.kinetic_energy) < 0).all()
            ek = ds.kinetic_energy / ds.kinetic_energy[0]
            ek1.append(float(ek[-1]))
            if resolution == 80:
                np.testing.assert_allclose(ek.sel(time=TIMES, method="nearest"),
                                           [0.784, 0.553, 0.330, 0.211, 0.142], atol=0.005)
    assert ek1 == sorted(ek1) and ek1[-1] < 0.15, ek1
