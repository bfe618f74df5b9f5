"""sphflow-tait's own tests: the closed forms against calculus, and a run of the stretching square.

References are analytic (the inverse, the derivative of e, the Taylor coefficients about rho0,
an adaptive quadrature of p / rho^2) or the built-in linear equation of state, whose difference
from Tait is known in closed form.
"""
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from scipy.integrate import quad

from sphflow.model import registry
from sphflow.plugin import EosContext
from sphflow_tait.eos import EOS, TaitOptions, density, internal_energy, parameters, pressure

EPS = np.finfo(float).eps
RHO0, C0 = 1000.0, 20.0
SPHFLOW = Path(sys.executable).with_name("sphflow")
STRETCH = Path(__file__).resolve().parents[3] / "cases" / "stretch.yaml"


def prm(gamma=7.0, background=0.0, rho0=RHO0, c0=C0):
    """``background`` in units of B = rho0 c0^2 / gamma."""
    b = rho0 * c0**2 / gamma
    return parameters(EosContext(rho0=rho0, c0=c0), TaitOptions(gamma=gamma, background_pressure=background * b))


CASES = [(1.4, 0.0), (7.0, 0.0), (7.0, 1.0), (7.0, 100.0)]  # (gamma, p_b / B)


def sphflow(*args):
    return subprocess.run([str(SPHFLOW), *map(str, args)], capture_output=True, text=True, timeout=600,
                          env={**os.environ, "COLUMNS": "200"})


def test_registered_by_this_distribution():
    info = registry.info("eos", "tait")
    assert info.distribution == "sphflow-tait" and info.target == "sphflow_tait.eos:EOS"
    assert registry.get("eos", "tait") is EOS and EOS.options is TaitOptions
    listing = sphflow("plugins")
    assert listing.returncode == 0, listing.stderr
    row = next(line.split() for line in listing.stdout.splitlines() if "tait" in line.split())
    assert {"ok", "sphflow-tait", "sphflow_tait.eos:EOS"} <= set(row)
    assert "sphflow.equations_of_state" in listing.stdout


@pytest.mark.parametrize("gamma, background", CASES)
def test_density_inverts_pressure_to_round_off(gamma, background):
    """rho -> p -> rho over 0.5 rho0 .. 1.5 rho0. p is rounded to ~1 ulp of |p|, and the inverse
    turns that into a relative density error of |p| / (gamma B x^gamma) (its condition number,
    large where x^gamma << 1 or p_b >> B); the inverse's own arithmetic adds about 1 ulp. The
    allowance is 2 ulp times (1 + condition); the largest ratio measured is 0.91."""
    p_ = prm(gamma, background)
    rho = RHO0 * np.linspace(0.5, 1.5, 2001)
    x = rho / RHO0
    condition = (np.abs(x**gamma - 1.0) + background) / (gamma * x**gamma)
    back = np.array([density(pressure(r, p_), p_) for r in rho])
    assert np.all(np.abs(back - rho) / rho <= 2.0 * EPS * (1.0 + condition))
    assert pressure(RHO0, p_) == p_[3]  # p(rho0) = p_b exactly


@pytest.mark.parametrize("gamma, background", CASES)
def test_internal_energy_is_the_integral_of_p_over_rho_squared(gamma, background):
    """e(rho0) = 0 exactly; e(rho) against scipy's adaptive quadrature of p / r^2 from rho0 (asked for
    1e-13 relative, reached to round-off here). Measured over the 16 points: at most 1.7 ulp of
    |e| where |e| dominates (p_b = 100 B) and 0.40 ulp of c0^2 |d| near rho0, the closed form's
    cancellation floor (d = rho/rho0 - 1); allowed 4 ulp of |e| plus 1 ulp of c0^2 |d|."""
    p_ = prm(gamma, background)
    assert internal_energy(RHO0, p_) == 0.0
    for x in (0.7, 0.99, 1.001, 1.3):
        rho = x * RHO0
        exact, _ = quad(lambda r: pressure(r, p_) / r**2, RHO0, rho, epsabs=0.0, epsrel=1e-13)
        floor = EPS * C0**2 * abs(x - 1.0)
        assert abs(internal_energy(rho, p_) - exact) <= 4 * EPS * abs(exact) + floor


@pytest.mark.parametrize("gamma, background", CASES)
def test_de_drho_is_p_over_rho_squared_at_second_order(gamma, background):
    """Central differences of e with h = 1e-2 rho0 / 2^k, k = 0..3: the error against p / rho^2 falls
    as h^2. The O(h^4) term moves the observed order by O((gamma h / rho)^2): measured at most
    4.4e-4 (gamma 7, p_b = 0; round-off, ~eps e / h, is 1e-8 of the error), so the orders must be
    2 within 1e-3."""
    p_ = prm(gamma, background)
    for x in (0.8, 0.999, 1.05, 1.3):
        rho = x * RHO0
        h = 1e-2 * RHO0 / 2.0 ** np.arange(4)
        fd = np.array([(internal_energy(rho + s, p_) - internal_energy(rho - s, p_)) / (2 * s) for s in h])
        err = np.abs(fd - pressure(rho, p_) / rho**2)
        orders = np.log2(err[:-1] / err[1:])
        assert np.all(np.abs(orders - 2.0) < 1e-3), (x, orders)


@pytest.mark.parametrize("gamma", [1.4, 7.0])
def test_linear_limit_sound_speed_is_c0(gamma):
    """dp/drho at rho0 by central differences: the error against c0^2 is h^2 p'''(rho0) / 6 with
    p''' = c0^2 (gamma - 1)(gamma - 2) / rho0^2, so err / h^2 tends to that coefficient: the relative
    O(h^2) correction measured 6.0e-7, 1.5e-7, 3.7e-8 (gamma 7) and 2.1e-7, 4.0e-8, -2.5e-9 (1.4),
    falling fourfold per halving of h, allowed 1e-6. And the coefficients of p - p_linear and
    e - e_linear in d = rho/rho0 - 1, with their next terms (Taylor series of the closed forms):
    (p - p_lin)/(rho0 c0^2 d^2) = (gamma-1)/2 + (gamma-1)(gamma-2) d/6 + (gamma-1)(gamma-2)(gamma-3) d^2/24,
    (e - e_lin)/(c0^2 d^3) = (gamma-1)/6 + (gamma-1)((gamma-2)/6 - 1) d/4 + c d^2 (c in the test).
    Each is asserted to its d term; the allowance is the size of the d^2 term plus gamma^4 d^3
    for the rest (measured: p 5.0e-6 against 5.0e-6 + 2.4e-6 at gamma 7, d = 1e-3; e 8.0e-7
    against 8.0e-7 + 2.4e-6 at gamma 7 and 1.47e-7 against 1.39e-7 + 3.8e-9 at gamma 1.4), and
    for e the rounding of the closed forms over c0^2 d^3 on top: measured 1.7e-5 at d = 1e-4 for
    both gamma; allowed EPS / (10 d^3), 2.2e-5 at d = 1e-4 and 2.2e-8 at 1e-3."""
    p_ = prm(gamma)
    h = 1e-3 * RHO0 / 2.0 ** np.arange(3)
    slope = np.array([(pressure(RHO0 + s, p_) - pressure(RHO0 - s, p_)) / (2 * s) for s in h])
    third = C0**2 * (gamma - 1.0) * (gamma - 2.0) / RHO0**2
    np.testing.assert_allclose((slope - C0**2) / h**2, third / 6.0, rtol=1e-6, atol=1e-9 * C0**2 / RHO0**2)
    linear = registry.get("eos", "linear")
    lin = np.array([C0**2, RHO0])
    for d in (1e-3, 1e-4):
        rho = RHO0 * (1.0 + d)
        dp = (pressure(rho, p_) - linear.pressure(rho, lin)) / (RHO0 * C0**2 * d**2)
        de = (internal_energy(rho, p_) - linear.internal_energy(rho, lin)) / (C0**2 * d**3)
        g1, g2, g3 = gamma - 1.0, gamma - 2.0, gamma - 3.0
        assert dp == pytest.approx(g1 / 2.0 + g1 * g2 * d / 6.0, abs=abs(g1 * g2 * g3) * d**2 / 24.0 + gamma**4 * d**3)
        e_d2 = (g1 * g2 * g3 / 24.0 - g1 * g2 / 3.0 + 1.5 * g1) / 5.0  # the d^2 coefficient
        assert de == pytest.approx(g1 / 6.0 + g1 * (g2 / 6.0 - 1.0) * d / 4.0,
                                   abs=abs(e_d2) * d**2 + gamma**4 * d**3 + EPS / (10.0 * d**3))


def test_options_are_validated_before_anything_runs():
    bad = sphflow("run", STRETCH, "--set", "physics.equation_of_state.name=tait",
                  "--set", "physics.equation_of_state.gamma=1")
    assert bad.returncode == 2 and "greater than 1" in bad.stderr and "Traceback" not in bad.stderr


def _run(eos, out):
    res = sphflow("run", STRETCH, "--out", out, "--set", f"physics.equation_of_state={eos}",
                  "--set", "discretization.resolution=20", "--set", "time.t_end=0.1",
                  "--set", "output.snapshots=true")
    assert res.returncode == 0, res.stderr
    ds = xr.load_dataset(out / "stretch.nc")
    assert ds.attrs["status"] == "completed"
    return ds


def _elastic_energy(ds, e, params, m):
    """sum_i m_i e(rho_i) at each frame of a run's snapshots."""
    return np.array([np.sum(m * [e(r, params) for r in rho]) for rho in ds.rho.values])


def test_stretching_square_with_tait_follows_the_linear_run(tmp_path):
    """cases/stretch.yaml (rho0 = 1, c0 = 10, L = 1) at L/dx = 20 to t = 0.1, Tait against linear,
    from the same initial state (the scene maps its pressure to density with the linear law).

    P_V(0) depends on positions, velocities and densities only, so it is equal (bit-identical
    measured). For E_k: the scheme's energy exchange, d/dt (E_k + sum m e(rho)) = P_V, holds for
    either EOS, so with de = e_tait - e_lin = c0^2 (gamma - 1) d^3 / 6 + O(d^4), d = rho/rho0 - 1,

        dE_k(t) = - [sum m de(rho_tait)]_0^t                                  (exchange)
                  - [sum m e_lin(rho_tait) - sum m e_lin(rho_lin)]_0^t        (elastic response)
                  + int_0^t (P_V,tait - P_V,lin) dt                           (viscous response)

    (up to the two runs' RK4 energy errors). The exchange, the energy the difference of the two
    laws itself moves in or out of E_k (the integral over rho^2 of their pressure difference
    rho0 c0^2 (gamma - 1) d^2 / 2), has the scale X = max over the frames of
    sum m c0^2 (gamma - 1) |d|^3 / 6 on the Tait run's own densities; the two responses are first
    order in the same difference, so of the same scale. Each term over X, measured at L/dx =
    16 / 20 / 24 (X = 9.8e-7 / 6.7e-7 / 5.8e-7, d_max 0.0045 / 0.0042 / 0.0043):

        exchange 0.355 / 0.413 / 0.516    elastic 1.066 / 1.022 / 0.888
        viscous  0.715 / 0.737 / 0.640    E_k     0.931 / 1.127 / 1.136

    The allowance of each is its largest ratio plus its spread over the three (exchange 0.68,
    elastic 1.24, viscous 0.83, E_k 1.34). A Tait law with the wrong stiffness (B = rho0 c0^2,
    sound speed sqrt(7) c0) moves E_k by 2.4e-4, 360 X, and fails."""
    lin, tait = _run("linear", tmp_path / "linear"), _run("tait", tmp_path / "tait")
    assert tait.attrs["plugin_physics_equation_of_state"].startswith("tait (sphflow-tait 0.1.0")
    rho0, c0, gamma = 1.0, 10.0, TaitOptions().gamma
    tait_prm = parameters(EosContext(rho0=rho0, c0=c0), TaitOptions())
    linear, lin_prm = registry.get("eos", "linear"), np.array([c0**2, rho0])
    # the run's pressures are this plugin's p(rho)
    np.testing.assert_allclose(tait.p.values.ravel(), [pressure(r, tait_prm) for r in tait.rho.values.ravel()],
                               rtol=1e-12, atol=1e-14)
    assert tait.viscous_power.values[0] == pytest.approx(lin.viscous_power.values[0], rel=4 * EPS, abs=0.0)

    d_max = max(float(np.abs(ds.rho.values / rho0 - 1.0).max()) for ds in (lin, tait))
    assert d_max < 0.01  # the weakly compressible regime the expansion is made in
    m = tait.rho.values[0] * tait.attrs["dx"] ** 2  # the scene's masses, rho(0) dx^2
    d = np.abs(tait.rho.values / rho0 - 1.0)
    scale = float((m * c0**2 * (gamma - 1.0) / 6.0 * d**3).sum(axis=1).max())
    lin_of_tait = _elastic_energy(tait, linear.internal_energy, lin_prm, m)
    exchange = _elastic_energy(tait, internal_energy, tait_prm, m) - lin_of_tait
    elastic = lin_of_tait - _elastic_energy(lin, linear.internal_energy, lin_prm, m)
    dpv = tait.viscous_power.values - lin.viscous_power.values
    viscous = np.concatenate([[0.0], np.cumsum(0.5 * (dpv[1:] + dpv[:-1]) * np.diff(tait.time.values))])
    dek = tait.kinetic_energy.values - lin.kinetic_energy.values
    for name, term, allowed in (("exchange", exchange - exchange[0], 0.68), ("elastic", elastic - elastic[0], 1.24),
                                ("viscous", viscous, 0.83), ("E_k", dek, 1.34)):
        assert np.abs(term).max() <= allowed * scale, (name, np.abs(term).max() / scale)
