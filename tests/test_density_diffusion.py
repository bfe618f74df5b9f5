"""Density-diffusion terms against their defining property (PHYSICS.md 2): the Antuono term
vanishes for a linear density field, also where the free surface truncates the kernel, because
its renormalised gradient is exact there; the Molteni-Colagrossi term (delta h c0 times the
Morris Laplacian) diffuses it at first order in the gradient where the support is truncated
and only at second order inside (through the volumes m / rho_j, which vary with the density)."""
import numpy as np
import pytest

from sphflow.loop.rhs import Physics, evaluate
from support import lattice

DX, RHO0, C0, DELTA = 0.05, 1000.0, 10.0, 0.1


def diffusion(name, slope=0.01):
    """D_i = drho/dt with the term minus drho/dt without it, for rho = rho0 (1 + slope (x + 2y))."""
    x = lattice(16, DX, 2)
    rho = RHO0 * (1.0 + slope * (x[:, 0] + 2.0 * x[:, 1]))
    v = np.zeros_like(x)
    m = RHO0 * DX**2 * np.ones(len(x))
    phys = Physics(dim=2, h=4 / 3 * DX, rho0=RHO0, c0=C0, mu=0.0)
    with_term = evaluate(x, v, rho, m, phys, diffusion=name).drho.copy()
    without = evaluate(x, v, rho, m, phys).drho
    interior = np.all(np.abs(x) < x.max() - 3 * 4 / 3 * DX, axis=1)  # full kernel support
    return with_term - without, interior


def test_antuono_leaves_a_linear_density_field_alone_everywhere():
    d, _ = diffusion("antuono")
    scale = DELTA * 4 / 3 * DX * C0 * RHO0 * 0.01 / DX  # delta h c0 times |grad rho| / dx
    assert np.abs(d).max() < 1e-9 * scale


def test_molteni_colagrossi_diffuses_a_linear_field_at_first_order_only_at_the_free_surface():
    d, interior = diffusion("molteni_colagrossi")
    half, _ = diffusion("molteni_colagrossi", slope=0.005)
    surface = np.argmax(np.abs(d) * ~interior)
    inside = np.argmax(np.abs(d) * interior)
    assert d[surface] / half[surface] == pytest.approx(2.0, rel=0.02)  # first order in the gradient
    assert d[inside] / half[inside] == pytest.approx(4.0, rel=0.02)  # second order
    assert abs(d[inside]) < 0.05 * abs(d[surface])


@pytest.mark.parametrize("name", ["molteni_colagrossi", "antuono"])
def test_diffusion_conserves_mass(name):
    """sum_i V_i D_i = 0: V_i V_j times the pair term is antisymmetric in i, j (for Antuono's too:
    G_i + G_j is symmetric and r_ij antisymmetric)."""
    x = lattice(12, DX, 2)
    rng = np.random.default_rng(3)
    rho = RHO0 * (1.0 + 0.01 * rng.standard_normal(len(x)))
    m = RHO0 * DX**2 * np.ones(len(x))
    phys = Physics(dim=2, h=4 / 3 * DX, rho0=RHO0, c0=C0, mu=0.0)
    base = evaluate(x, np.zeros_like(x), rho, m, phys).drho.copy()
    d = evaluate(x, np.zeros_like(x), rho, m, phys, diffusion=name).drho - base
    assert abs(np.sum(m / rho * d)) < 1e-12 * np.sum(m / rho * np.abs(d))
