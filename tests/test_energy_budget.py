"""The energy budget closes: every joule of E_k + E_el goes to a recorded term (issue 14).

Semi-discretely d(E_k + E_el)/dt is the sum of the energy_rates terms (fluid-fluid pressure
power and elastic rate cancel pair by pair), checked at every frame to round-off. Over a run the
step integrals (sphflow/energy/rate_integrals.py, RK4's own weights) leave only the time integrator's
error. Measured (res 10, t_end 0.5 s, the tank's budget of 2.8 J m-1 of wall pressure work):
residual 1.55e-6 of the largest flow at cfl 0.5 and 2.3e-8 at cfl 0.25, a factor 68 for half
the step, so the residual is the integrator's (RK4: 16 expected; the kernel's cut-off makes the
rates slightly rough, which the bounds below leave a factor 2 for). The trapezoid over the
frames alone (every 0.1 s) leaves 19%: the tank's rates swing with the acoustic period.
"""
import numpy as np
import pytest
import xarray as xr

from sphflow.energy.budget import budget, integrate
from sphflow.energy.rate_integrals import RateIntegrals, weights
from support import sphflow
from test_run_endings import killed_and_resumed

BUDGET = "output.diagnostics=[energy, energy_budget, energy_rates]"
WALL_TERMS = ("wall_viscous_power", "wall_pressure_power", "wall_elastic_rate")


def run(tmp_path, case, name, *sets):
    args = ["run", case, "--out", tmp_path, "--set", BUDGET, "--set", "output.snapshots=false", "--set", f"name={name}"]
    res = sphflow(*args, *[a for s in sets for a in ("--set", s)])
    assert res.returncode == 0, res.stderr
    ds = xr.open_dataset(res.stdout.strip().splitlines()[-1]).load()
    assert ds.attrs["status"] == "completed"
    return ds


def test_step_rule_is_rk4s_weights_and_exact_for_cubics():
    assert np.allclose(weights(np.array([0.0, 0.5, 1.0])), [1 / 6, 2 / 3, 1 / 6], rtol=1e-14)
    rates = RateIntegrals(1)
    t = np.linspace(0.0, 1.0, 8)
    rates.sample(0.0, np.array([0.0]))  # a frame at t = 0, then RK4's stage times on each step
    for t0, t1 in zip(t[:-1], t[1:]):
        for s in (t0, 0.5 * (t0 + t1), 0.5 * (t0 + t1), t1):
            rates.sample(s, np.array([s**3]))
        rates.step(t0, t1)
    assert rates.total[0] == pytest.approx(0.25, rel=1e-14)  # Simpson is exact for a cubic


def test_trapezoid_error_estimate_is_richardsons():
    t = np.linspace(0.0, np.pi, 11)
    total, error = integrate(t, np.sin(t))
    assert error == pytest.approx(2.0 - total, rel=0.01)  # (T_h - T_2h)/3 for an O(h^2) rule


def test_tank_budget_closes_at_the_integrators_order_and_gravity_is_the_potential(tmp_path):
    closing = {}
    for cfl in (0.5, 0.25):
        ds = run(tmp_path, "cases/hydrostatic_tank.yaml", f"tank{cfl}", "discretization.resolution=10",
                 "time.t_end=0.5", f"time.cfl={cfl}")
        b = budget(ds)
        assert b.identity <= 1e-12 * b.scale  # the pair identity at every frame: 5e-15 of 2.8 measured
        nonzero = [abs(line.value) for line in b.terms if line.value != 0.0]
        assert len(nonzero) == 6  # viscous, the three wall terms, diffusion and gravity all work here
        assert abs(b.residual) < 1e-3 * min(nonzero)  # small beside the smallest term (measured 0.18e-3 at 0.5)
        # x_{n+1} - x_n = dt sum b_s u_s, and the step integrals use the same weights, so a linear
        # potential closes to round-off of E_pot (~1e4 J m-1 here)
        assert abs(b.potential_residual) < 1e-14 * abs(float(ds.potential_energy[0]))
        closing[cfl] = b.residual / b.scale
    assert abs(closing[0.25]) < abs(closing[0.5]) / 8  # half the step: 1/68 measured, 1/16 for RK4


def test_wall_free_case_has_no_wall_work_and_closes(tmp_path):
    ds = run(tmp_path, "cases/stretch.yaml", "stretch", "discretization.resolution=10",
             "physics.density_diffusion=antuono", "time.t_end=0.2", "output.every=0.02")
    for name in WALL_TERMS + ("body_power",):
        assert np.all(ds[name].values == 0.0) and np.all(ds[f"{name}_integral"].values == 0.0)
    b = budget(ds)
    diffusion = next(line.value for line in b.terms if line.label.startswith("density diffusion"))
    assert diffusion < 0.0  # diffusion only takes elastic energy away
    assert abs(b.residual) < 1e-3 * abs(diffusion)  # measured 2.9e-5 of diffusion's 3.0e-4 J m-1


def test_couette_walls_put_in_what_the_fluid_dissipates(tmp_path):
    """The sliding lid's work is the walls' only way in: at the steady state the wall work
    balances the fluid pairs' dissipation (what is left is the start-up's remaining transient,
    e^(-pi^2 nu t / L^2) ~ 1e-4 at t = 1 s; the imbalance measured 7.4e-4 of the lid's work)."""
    ds = run(tmp_path, "cases/couette.yaml", "couette", "discretization.resolution=15")
    work, dissipation = float(ds.wall_work_rate[-1]), float(ds.viscous_power_fluid[-1])
    assert work > 0.0 > dissipation
    assert abs(work + dissipation) < 2e-3 * work
    b = budget(ds)
    assert sum(line.value for line in b.terms if line.label.startswith("wall work")) > 0.0
    assert abs(b.residual) < 1e-4 * b.scale  # measured 2.2e-5: the impulsive start under RK4


def test_monaghans_form_closes_with_its_partner_and_not_with_the_paper_continuity(tmp_path):
    """Monaghan's pressure gradient with its energy partner, the mass continuity form (issue 19),
    on the stretching square (L/dx = 20, t A0 = 0.2; the fluid pairs' pressure power and elastic
    rate cancel only for partners). Measured with the partner: residual 1.78e-7 of the largest flow (the viscous
    dissipation, 3.15e-2 J m-1) at cfl 0.5 and 2.03e-8 at cfl 0.25, 8.8 times less for half the
    step (observed order 3.1; RK4's 16 is not reached, the kernel's cut-off makes the rates
    slightly rough); rate identity 2.8e-17 W at every frame. With the paper's continuity form
    instead (not its partner) the fluid pairs' exchange is left out: identity 1.1e-4 W, residual
    3.19e-4 at both steps, i.e. not the integrator's. So: the partnered residual must fall at
    least at second order with the step (a factor 4; a missing term does not fall at all), the
    identity hold to round-off, and the crossed residual stay above the partnered one by the
    exchange (1000 times measured; asked: 100)."""
    closing = {}
    for cfl in (0.5, 0.25):
        ds = run(tmp_path, "cases/stretch.yaml", f"monaghan{cfl}", "physics.pressure_gradient=monaghan",
                 "discretization.resolution=20", "time.t_end=0.2", "output.every=0.02", f"time.cfl={cfl}")
        assert ds.attrs["plugin_physics_pressure_gradient"].startswith("monaghan (sphflow ")
        b = budget(ds)
        assert b.identity <= 1e-12 * b.scale
        closing[cfl] = abs(b.residual) / b.scale
    assert closing[0.25] < closing[0.5] / 4
    crossed = budget(run(tmp_path, "cases/stretch.yaml", "crossed", "physics.pressure_gradient=monaghan",
                         "physics.continuity=volume", "discretization.resolution=20", "time.t_end=0.2",
                         "output.every=0.02"))
    assert crossed.identity > 1e-6 * crossed.scale
    assert abs(crossed.residual) / crossed.scale > 100 * closing[0.5]


def test_budget_of_a_run_without_the_rates_is_refused(tmp_path):
    res = sphflow("run", "cases/stretch.yaml", "--out", tmp_path, "--set", "discretization.resolution=10",
                  "--set", "time.t_end=0.02", "--set", "output.every=0.01")
    assert res.returncode == 0, res.stderr
    res = sphflow("budget", res.stdout.strip().splitlines()[-1])
    assert res.returncode == 2 and "Traceback" not in res.stderr
    assert len(res.stderr.strip().splitlines()) == 1 and "energy_rates" in res.stderr


def test_step_integrals_resume_bit_for_bit(tmp_path, monkeypatch):
    """The integrals travel in the checkpoint: a run killed after a few frames and resumed ends
    with the uninterrupted run's dataset, integrals included, to the last bit."""
    monkeypatch.setenv("HDF5_USE_FILE_LOCKING", "FALSE")
    full, cut = killed_and_resumed(tmp_path, "--set", BUDGET, "--set", "physics.density_diffusion=antuono")
    with xr.open_dataset(full) as a, xr.open_dataset(cut) as b:
        assert b.attrs["status"] == "completed" and a.sizes["time"] == b.sizes["time"] == 31
        assert np.any(a.viscous_power_fluid_integral.values != 0.0)
        xr.testing.assert_identical(a.drop_attrs(), b.drop_attrs())
