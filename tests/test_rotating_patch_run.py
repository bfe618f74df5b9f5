"""The rotating patch run (test A): MG follows the exact dissipation, Morris the theory's excess.

At the rim n.D.n = 0 and D_nt = 0, so MG's free-surface term vanishes and MG dissipates
2 mu int D:D; Morris dissipates mu int |grad u|^2 = 2 mu int D:D + 2 pi mu R^2 omega(R)^2
(PHYSICS.md 4.4), 3.4 times the exact rate at t = 0 and non-zero even for rigid rotation.
"""
import numpy as np
import pytest
import xarray as xr

from support import sphflow

CASE = "cases/rotating_patch.yaml"


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    out = tmp_path_factory.mktemp("rotating")
    paths = {}
    for viscous in ("monaghan_gingold", "morris"):
        res = sphflow("run", CASE, "--out", out, "--set", f"physics.viscous={viscous}", "--set", f"name={viscous}",
                      "--set", "discretization.resolution=25", "--set", "time.t_end=3", "--set", "output.every=0.25")
        assert res.returncode == 0, res.stderr
        paths[viscous] = res.stdout.strip().splitlines()[-1]
    return {k: xr.open_dataset(p) for k, p in paths.items()}


def test_mg_viscous_power_follows_the_exact_rate(runs):
    """Within 7% over the run at R/dx = 25, and never further off than at t = 0: the offset is
    MG's lattice anisotropy on rings at h/dx = 4/3 (PHYSICS.md 4.4: -4.9% at R/dx = 200; -6.0%
    measured here at t = 0), not a free-surface error, and it does not grow as the flow evolves."""
    ds = runs["monaghan_gingold"]
    assert ds.attrs["status"] == "completed"
    err = np.abs(ds.viscous_power_error)
    assert err.max() < 0.07 and err.max() <= err[0] + 0.005, ds.viscous_power_error.values
    assert np.abs(ds.kinetic_energy_error).max() < 0.005  # rho = rho0 + p/c0^2 and the ring areas


def test_each_operator_dissipates_its_own_continuous_limit(runs):
    """On the run's own field: MG's P_V against -2 mu int D:D, Morris's against -mu int |grad u|^2
    (the renormalised gradient; its own error at R/dx = 25 is a few per cent at the ragged rim)."""
    mg, mo = runs["monaghan_gingold"], runs["morris"]
    np.testing.assert_allclose(mg.viscous_power / mg.dissipation_2muDD, 1.0, atol=0.08)
    np.testing.assert_allclose(mo.viscous_power / mo.dissipation_mu_gradu2, 1.0, atol=0.05)
    # and so Morris departs from the exact rate by the factor the theory predicts at t = 0
    ratio = float(mo.viscous_power[0] / mo.dEk_dt_exact[0])
    predicted = float(mo.morris_rate_exact[0] / mo.dEk_dt_exact[0])  # 3.391
    assert ratio == pytest.approx(predicted, rel=0.05)
    assert float(mo.kinetic_energy[-1]) < float(mg.kinetic_energy[-1])


def test_mg_conserves_angular_momentum_under_the_central_force(runs):
    """Pair forces along r_ij and a central body force exert no torque: drift at round-off."""
    L = runs["monaghan_gingold"].angular_momentum
    assert np.abs(L / L[0] - 1).max() < 1e-12
    L_mo = runs["morris"].angular_momentum
    assert float(L_mo[-1] / L_mo[0]) < 1 - 1e-4  # Morris spins the patch down
