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
    """The offset of MG's P_V from the exact rate is its lattice anisotropy on rings at h/dx =
    4/3, present at t = 0 (-5.95% at R/dx = 25; its convergence to PHYSICS.md's -4.9% is the
    test below), not a free-surface error: it never grows as the flow evolves (measured: it
    shrinks steadily to -4.3% at t = 3 s), so no frame may be further off than the first."""
    ds = runs["monaghan_gingold"]
    assert ds.attrs["status"] == "completed"
    err = np.abs(ds.viscous_power_error.values)
    assert (err <= err[0]).all() and err[-1] < err[0], ds.viscous_power_error.values
    assert np.abs(ds.kinetic_energy_error).max() < 0.005  # rho = rho0 + p/c0^2 and the ring areas


def initial_offset(resolution: int) -> float:
    """MG's P_V(0) / exact - 1 on the case's ring layout at R/dx = resolution (frozen particles)."""
    from sphflow.model.compose import compose
    from sphflow.case.load import load_case
    from sphflow.run.simulation import Simulation

    sim = Simulation(compose(load_case(CASE, {"discretization.resolution": resolution})))
    frame = sim.frame(0.0)
    return float(np.sum(frame.m[:, None] * frame.v * frame.acc_viscous) / sim.reference_at(0.0)["dEk_dt"] - 1)


def test_mg_initial_offset_converges_to_the_ring_anisotropy():
    """At t = 0 the offset converges at second order (measured differences 0.0080, 0.0020,
    0.0005 from R/dx = 25 to 200) to the -4.9% PHYSICS.md 4.4 derives for rings at R/dx = 200
    (printed to 0.1%, so +-0.0005; R/dx = 200 lies 1.7e-4 from the limit): Richardson from R/dx
    = 50 and 100 must land within 0.0005 + 0.0002 of it."""
    e25, e50, e100 = (initial_offset(r) for r in (25, 50, 100))
    assert 3.0 < (e25 - e50) / (e50 - e100) < 5.0, (e25, e50, e100)
    limit = e100 + (e100 - e50) / 3.0
    assert limit == pytest.approx(-0.049, abs=7e-4), (e25, e50, e100, limit)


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
