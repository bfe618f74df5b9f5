"""The pressure gradient and the continuity term as plugins, and their energy partners (issue 19).

A pressure gradient declares the continuity form with which the fluid pairs exchange kinetic and
elastic energy exactly (plugin.PressureGradient.energy_partner); the energy budget counts on it.
Checked here on a disordered cloud, where nothing cancels by symmetry of the arrangement:
sum m u . a + sum m (p / rho^2) drho, the semi-discrete d(E_k + E_el)/dt of an inviscid right-hand
side, is round-off for each declared pair and not for the crossed ones; both pressure forms
conserve linear momentum.
"""
import numpy as np
import pytest

from sphflow.model import registry
from sphflow.energy.rates import energy_partners
from sphflow.loop.rhs import Physics, evaluate
from support import lattice

DX, H_OVER_DX, C0, RHO0 = 0.1, 1.5, 10.0, 1.0


def cloud(seed=3):
    """A jittered 2D lattice (30 % of dx) with densities +-10 %, masses +-20 %, random velocities."""
    rng = np.random.default_rng(seed)
    x = lattice(14, DX, 2) + rng.uniform(-0.3, 0.3, (196, 2)) * DX
    rho = RHO0 * (1.0 + rng.uniform(-0.1, 0.1, 196))
    m = RHO0 * DX**2 * (1.0 + rng.uniform(-0.2, 0.2, 196))
    return x, rng.normal(size=(196, 2)), rho, m


def energy_rate(pressure, continuity):
    """(d(E_k + E_el)/dt, sum |pressure power|, |sum m a|, sum |m a|) of an inviscid right-hand side."""
    x, v, rho, m = cloud()
    phys = Physics(dim=2, h=H_OVER_DX * DX, rho0=RHO0, c0=C0, mu=0.0)
    r = evaluate(x, v, rho, m, phys, pressure_gradient=pressure, continuity=continuity)
    p = C0**2 * (rho - RHO0)  # the linear law's pressure
    power = m[:, None] * v * r.acc
    rate = float(power.sum() + np.sum(m * p / rho**2 * r.drho))
    force = m[:, None] * r.acc
    return rate, float(np.abs(power).sum()), float(np.abs(force.sum(axis=0)).max()), float(np.abs(force).sum())


@pytest.mark.parametrize("pressure, continuity", [("sum", "volume"), ("monaghan", "mass")])
def test_declared_partners_exchange_energy_exactly(pressure, continuity):
    assert energy_partners(registry.get("pressure_gradient", pressure), registry.get("continuity", continuity))
    rate, scale, momentum, forces = energy_rate(pressure, continuity)
    assert abs(rate) < 1e-12 * scale  # round-off of the double sums
    assert momentum < 1e-12 * forces  # antisymmetric pair forces


@pytest.mark.parametrize("pressure, continuity", [("sum", "mass"), ("monaghan", "volume")])
def test_crossed_forms_do_not(pressure, continuity):
    """The crossed pairs differ by terms in the density ratios, of the order of the +-10 %
    density spread times the pressure power: far above round-off."""
    assert not energy_partners(registry.get("pressure_gradient", pressure), registry.get("continuity", continuity))
    rate, scale, _, _ = energy_rate(pressure, continuity)
    assert abs(rate) > 1e-3 * scale


def test_builtin_partners_declare_each_other():
    for name in ("sum", "monaghan"):
        partner = registry.get("pressure_gradient", name).energy_partner
        assert registry.get("continuity", partner).energy_partner == name


def test_monaghan_form_is_the_textbook_sum():
    """The plugin's pair, summed by the loop and divided by rho_i, against
    -sum_j m_j (p_i/rho_i^2 + p_j/rho_j^2) grad_i W_ij written out in numpy (the kernel's own
    gradient factor, evaluated in Python)."""
    x, v, rho, m = cloud()
    h = H_OVER_DX * DX
    r = evaluate(x, v, rho, m, Physics(dim=2, h=h, rho0=RHO0, c0=C0, mu=0.0), pressure_gradient="monaghan")
    p = C0**2 * (rho - RHO0)
    rij = x[:, None, :] - x[None, :, :]
    q2 = (rij**2).sum(-1) / h**2
    dwq = np.vectorize(registry.get("kernel", "gaussian").dwq.py_func)
    fr = np.where((q2 < 9.0 * (1 - 1e-12)) & (q2 > 0), dwq(q2, 2) / h**4, 0.0)  # (dW/dr)/r
    P = p / rho**2
    expected = -np.einsum("j,ij,ijk->ik", m, (P[:, None] + P[None, :]) * fr, rij)
    assert np.allclose(r.acc, expected, rtol=0, atol=1e-10 * np.abs(expected).max())
