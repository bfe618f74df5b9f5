"""MG on the stretching square converges to the continuum once the particles are regularised.

Reference: the independent continuum solution (Taylor-Hood finite elements, docs/continuum.md);
the gap is the `reference` diagnostic's kinetic_energy_error, (E_k/E_k0)_SPH / (E_k/E_k0)_ref - 1.
"""
import numpy as np
import pytest
import xarray as xr

from pathlib import Path

from support import sphflow

ROOT = Path(__file__).resolve().parents[1]

SHIFT = "physics.shifting={name: fickian, free_surface: true}"


def _gaps(tmp_path, name, resolution, *overrides):
    res = sphflow("run", ROOT / "cases/stretch.yaml", "--out", str(tmp_path), "--set", f"name={name}",
                  "--set", f"discretization.resolution={resolution}", "--set", "time.integrator=kick_drift_kick", *[a for o in overrides for a in ("--set", o)])
    assert res.returncode == 0, res.stderr
    with xr.open_dataset(tmp_path / f"{name}.nc") as ds:
        return ds.kinetic_energy_error.values


@pytest.mark.validation
def test_free_surface_shifting_turns_the_stalled_paper_setting_into_a_converging_one(tmp_path):
    """At the paper's h/dx = 4/3 the gap at t A0 = 1 shrinks by 1.2x from L/dx 20 to 40 without
    shifting (-0.320, -0.265: the lattice error, constant at fixed h/dx) and by 3.5x with the
    free-surface shifting and delta-SPH (-0.0431, -0.0124; measured 2026-12-20, KDK). Asked: at
    least first order (a factor 2 per doubling) with shifting, and below 1.5 without, the stall."""
    ratio = {}
    for label, extra in (("plain", ()), ("shifted", ("physics.density_diffusion=antuono", SHIFT))):
        coarse, fine = (_gaps(tmp_path, f"{label}{n}", n, *extra)[-1] for n in (20, 40))
        ratio[label] = abs(coarse) / abs(fine)
    assert ratio["shifted"] >= 2.0 and ratio["plain"] < 1.5, ratio


@pytest.mark.slow
def test_the_accurate_case_stays_within_one_percent_of_the_continuum(tmp_path):
    """cases/stretch_accurate.yaml as shipped: |gap| <= 1% at every recorded t A0 in [0, 1], the
    target of issue 18 (measured: largest 0.983% at t A0 = 0.48; about 5 minutes of CPU on one core)."""
    res = sphflow("run", ROOT / "cases/stretch_accurate.yaml", "--out", str(tmp_path), timeout=4 * 3600)
    assert res.returncode == 0, res.stderr
    with xr.open_dataset(tmp_path / "stretch_accurate.nc") as ds:
        assert float(np.abs(ds.kinetic_energy_error).max()) <= 0.01
