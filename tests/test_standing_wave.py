"""The free-surface claim of the paper on a real flow: the viscous standing wave (issue 14).

For the linear wave the flow is irrotational outside the thin bottom layer, so grad u is
symmetric and the Morris dissipation mu int |grad u|^2 is half of the Navier-Stokes one,
2 mu int D:D (PHYSICS.md 5.3 gives the same factor for the stretching square). Expected, from
the continuum: MG's energy decay rate equals the exact linear rate (standing_wave_reference,
checked on its own against Lamb's art. 349 and a Chebyshev solve), Morris's is about half of it
(0.515 with the no-slip bottom layer's share at kh = pi, where both operators see a shear).

Where it holds (docs/validation/standing_wave.md, rate fitted to the mode amplitude after t = 0.4 s,
4 s runs): at h/dx = 1.6, lambda/dx = 40, MG 1.119 / 1.101 / 0.940 of the exact rate and
Morris / MG 0.505 / 0.514 / 0.520 at Re_w 50 / 500 / 5000; at h/dx = 4/3, lambda/dx = 20, MG
0.970 / 1.042 at Re_w 50 / 500, Morris / MG 0.554 / 0.584. It does not hold at h/dx = 4/3,
lambda/dx >= 40, Re_w >= 500 (an extra 0.05 1/s through a lattice row-sliding mode: MG 1.836 of
the exact rate at lambda/dx 40, Re_w 500), the known defect below.

The tolerances are the change one halving of dx makes at the same setting (4 s runs), taken as
the discretisation error of the measured rate (MG does not converge to the exact rate at Re_w 50,
so nothing sharper can be asked): MG / exact 0.970 -> 1.120 (h/dx 4/3, Re_w 50) and 0.935 -> 1.101
(h/dx 1.6, Re_w 500); Morris / MG 0.464 -> 0.514 (h/dx 1.6, Re_w 500). The defect's 1.836 misses
by five times the tolerance.
"""
import numpy as np
import pytest
import xarray as xr

from sphflow.analysis.decay import fit_decay, fit_energy_decay
from support import sphflow

CASE = "cases/standing_wave.yaml"


NU = {50: "3.96994e-3", 500: "3.96994e-4", 5000: "3.96994e-5"}
H16 = "1.6"
FOUR_THIRDS = "1.3333333333333333"  # the paper's h/dx; the case file ships 1.6


def decay(tmp_path, viscous, resolution=20, re=50, t_end=2.0, h_over_dx=FOUR_THIRDS):
    """(B(t) fit rate, mode-energy fit rate, exact rate) of one run; the two fits must agree."""
    extra = ("--set", f"discretization.h_over_dx={h_over_dx}")
    res = sphflow("run", CASE, "--out", tmp_path, "--set", f"discretization.resolution={resolution}", "--set",
                  f"fluid.nu={NU[re]}", "--set", f"physics.viscous={viscous}", "--set", f"time.t_end={t_end}",
                  "--set", f"name={viscous}{resolution}", *extra, timeout=3600)
    assert res.returncode == 0, res.stderr
    with xr.open_dataset(res.stdout.strip().splitlines()[-1]) as ds:
        assert ds.attrs["status"] == "completed"
        omega = ds.attrs["reference_frequency"]
        fit = fit_decay(ds.time.values, ds.mode_amplitude.values, omega, start=0.4)
        assert fit.residual < 0.02  # a clean damped oscillation
        # measured -0.8% ... +1.5% at lambda/dx 20-80, h/dx 4/3; -1.5% at h/dx 1.6, lambda/dx 40
        assert fit.omega == pytest.approx(omega, rel=0.02)
        energy = fit_energy_decay(ds.time.values, ds.mode_energy.values, omega, start=0.4)
        assert ds.mode_energy_error.attrs["error_of"]
        return fit.rate, energy, ds.attrs["reference_energy_decay_rate"]


@pytest.mark.validation
def test_mg_dissipates_the_wave_at_the_exact_rate_and_morris_at_about_half(tmp_path):
    """h/dx = 4/3, lambda/dx = 20, Re_w 50, 2 s (6 + 9 s on a quiet core): MG 0.979 of the exact
    rate (0.970 in 4 s runs), Morris / MG 0.558 (resolved: 0.554 / 0.551 at lambda/dx 20 / 40,
    0.04 above the continuum's 0.515, within the 0.05 tolerance)."""
    mg, mg_energy, exact = decay(tmp_path, "monaghan_gingold")
    morris, morris_energy, _ = decay(tmp_path, "morris")
    assert mg / exact == pytest.approx(1.0, abs=0.150)
    assert morris / mg == pytest.approx(0.515, abs=0.05)
    # the mode energy (velocity and acceleration on the mode shape) decays as B^2 does: 0.2-0.4% apart measured
    assert mg_energy == pytest.approx(mg, rel=0.02) and morris_energy == pytest.approx(morris, rel=0.02)


@pytest.fixture(scope="module")
def mg_h16(tmp_path_factory):
    """MG at h/dx = 1.6, lambda/dx = 40, Re_w 500, 4 s: (rate, exact rate)."""
    rate, _, exact = decay(tmp_path_factory.mktemp("mg16"), "monaghan_gingold", 40, 500, 4.0, H16)
    return rate, exact


@pytest.mark.validation
def test_mg_rate_is_the_exact_one_at_h_over_dx_1_6(mg_h16):
    """The claim where it holds, Re_w 500 (docs 1.101; about 30 s on a quiet core)."""
    rate, exact = mg_h16
    assert rate / exact == pytest.approx(1.0, abs=0.166)


@pytest.mark.validation
def test_morris_is_the_continuum_share_of_mg_at_h_over_dx_1_6(tmp_path, mg_h16):
    """Morris / MG against the continuum's 0.515 at the same point (docs 0.514; Morris about 38 s)."""
    morris, _, _ = decay(tmp_path, "morris", 40, 500, 4.0, H16)
    assert morris / mg_h16[0] == pytest.approx(0.515, abs=0.05)


@pytest.mark.slow
@pytest.mark.parametrize("re", [50, 500, 5000])
def test_the_claim_holds_at_h_over_dx_1_6_at_every_reynolds_number(tmp_path, re):
    """lambda/dx = 40, h/dx = 1.6, 4 s as in cases/sweeps/standing_wave_h16.yaml (measured MG
    1.119 / 1.101 / 0.940, Morris / MG 0.505 / 0.514 / 0.520; 30-65 s a run)."""
    mg, _, exact = decay(tmp_path, "monaghan_gingold", 40, re, 4.0, H16)
    morris, _, _ = decay(tmp_path, "morris", 40, re, 4.0, H16)
    assert mg / exact == pytest.approx(1.0, abs=0.166)
    assert morris / mg == pytest.approx(0.515, abs=0.05)


@pytest.mark.validation
@pytest.mark.xfail(strict=True, reason="known defect (docs/notes/standing_wave_row_sliding.md): at h/dx = 4/3, "
                   "lambda/dx >= 40, Re_w >= 500 a lattice row-sliding mode takes an extra 0.05 1/s from the wave")
def test_mg_rate_is_the_exact_one_at_forty_particles_per_wavelength_and_h_over_dx_4_3(tmp_path):
    """h/dx = 4/3, lambda/dx = 40, Re_w 500, 2 s (about 22 s on a quiet core): MG measured 1.603
    of the exact rate (1.836 in 4 s runs), against the tolerance 0.166 of the claim's own test."""
    mg, _, exact = decay(tmp_path, "monaghan_gingold", 40, 500, 2.0)
    assert mg / exact == pytest.approx(1.0, abs=0.166)


def test_fit_energy_decay_recovers_a_known_rate_under_its_oscillation():
    t = np.linspace(0.0, 4.0, 201)
    e = 0.06 * np.exp(-0.3 * t) * (1 + 0.04 * np.sin(2 * 7.8 * t + 0.5)) * (1 + 1e-4 * np.sin(60 * t))
    assert fit_energy_decay(t, e, omega=7.8, start=0.4) == pytest.approx(0.3, rel=1e-3)


def test_fit_decay_recovers_a_known_oscillation():
    t = np.linspace(0.0, 4.0, 201)
    b = 0.04 * np.exp(-0.5 * 0.3 * t) * np.cos(7.8 * t + 0.2) + 1e-4 * np.sin(60 * t)
    fit = fit_decay(t, b, omega=7.5)
    assert fit.rate == pytest.approx(0.3, rel=0.01) and fit.omega == pytest.approx(7.8, rel=1e-3)


@pytest.mark.parametrize("sets, words", [
    (("scene.depth=0.512",), ("depth", "20.48 particle spacings", "whole number")),
    (("scene.wavelength=1.03",), ("depth", "whole number")),  # the spacing follows the wavelength
    (("physics.boundaries.1.period=[1.05, null]",), ("periodic along x with period 1 m", "1.05")),
    (("physics.boundaries.1.period=[1.0, 0.5]",), ("axis y is periodic in the case but not in scene",)),
])
def test_bad_geometry_is_one_message_and_exit_2(tmp_path, sets, words):
    """The strip's period is a whole number of spacings by construction (resolution = particles
    per wavelength); the depth must be one too, and the periodic handler must give the scene's period."""
    res = sphflow("run", CASE, "--out", tmp_path, *[a for s in sets for a in ("--set", s)])
    assert res.returncode == 2 and "Traceback" not in res.stderr, res.stderr
    assert len(res.stderr.strip().splitlines()) == 1 and all(w in res.stderr for w in words), res.stderr
    assert not list(tmp_path.glob("*.nc*"))
