"""`sphflow report` judges E_k(end) by the scene's reference over time when the runs recorded it
(the stretching square: the committed continuum solution), and says so."""
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from sphflow.sweep.report import _markdown
from sphflow.sweep.summary import summarise
from sphflow.sweep.combine import combine
from support import small_sweep

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "docs" / "data" / "stretch_continuum.nc"


@pytest.fixture(scope="module")
def sweep(tmp_path_factory):
    out, _ = small_sweep(tmp_path_factory.mktemp("report"), "cases/stretch.yaml",
                         "set: {time.t_end: 0.2, output.every: 0.05}\ngrid:\n  discretization.resolution: [8, 12]\n")
    with xr.open_dataset(combine(out)) as ds:
        return ds.load()


def test_the_kinetic_energy_error_is_against_the_continuum(sweep):
    """One error definition: the report's Ek(end) error is the number the reference diagnostic
    recorded, and both are (E_k/E_k0)_SPH / (E_k/E_k0)_continuum - 1 against the committed file."""
    (formulation,) = summarise(sweep)
    assert formulation.kinetic_energy_reference.startswith("continuum")
    with xr.open_dataset(DATA) as ref:
        ratio = float(ref.kinetic_energy.sel(time=0.2) / ref.kinetic_energy[0])  # a sample of the file: no spline
    ek = sweep.kinetic_energy.values
    expected = ek[:, -1] / ek[:, 0] / ratio - 1.0
    np.testing.assert_array_equal(formulation.error_kinetic_energy_end, sweep.kinetic_energy_error.values[:, -1])
    np.testing.assert_allclose(formulation.error_kinetic_energy_end, expected, rtol=1e-9)
    np.testing.assert_array_equal(sweep.kinetic_energy_error.values[:, 0], 0.0)  # each side over its own E_k(0)
    assert "continuum" in _markdown([formulation], "sweep.yaml")


def test_without_a_scene_reference_the_report_falls_back_to_richardson(sweep):
    (formulation,) = summarise(sweep.drop_vars([v for v in sweep.data_vars if v.endswith("_exact")]
                                               + ["kinetic_energy_error"]))
    assert formulation.kinetic_energy_reference.startswith("Richardson")
