"""MG's quadrature of 2 mu D:D on a particle lattice stretched by the flow (issue 12's cause).

The stretching square's particles are carried by u = A0 (x, -y): near the centre the square
lattice becomes one of spacings (s dx, dx / s), s = 1.1, 1.5, 1.9 at t A0 = 0.1, 0.5, 1. On such a
lattice, with the linear field u = D x, the MG pair sum dissipates per unit volume

    P = (1/2V) sum_j f_ij . u_ij,  f_ij the pair force of the operator,

which a consistent quadrature would make 2 mu D:D. Here each pair f_ij comes from sphflow's own
right-hand side (the registered MG plugin, renormalised Gaussian) on isolated particle pairs, and
is checked against the closed-form lattice sum of PHYSICS.md 1.1 (numpy, no sphflow), then the
ratio to 2 mu D:D is checked to behave as a quadrature error: large at h/dx = 4/3 and growing
with s (what makes MG over-dissipate in the runs, docs/continuum.md), small at h/dx = 3.
"""
import math

import numpy as np
import pytest

from sphflow.loop.rhs import Physics, evaluate

MU, RHO0, C0, DX, EPS = 0.05, 1.0, 10.0, 1.0, 0.01
SIGMA_2D = 1.0 / (math.pi * (1.0 - 10.0 * math.exp(-9.0)))  # renormalised Gaussian, support 3h


def _offsets(stretch: float, h: float) -> np.ndarray:
    n = int(3.0 * h * stretch / DX) + 2
    i, j = (a.ravel() for a in np.meshgrid(np.arange(-n, n + 1), np.arange(-n, n + 1), indexing="ij"))
    r = np.column_stack([i * stretch * DX, j * DX / stretch])
    r2 = (r * r).sum(axis=1)
    return r[(r2 > 0) & (r2 < (3.0 * h) ** 2 * (1 - 1e-9))]


def _strain(angle_deg: float) -> np.ndarray:
    c, s = math.cos(math.radians(angle_deg)), math.sin(math.radians(angle_deg))
    rot = np.array([[c, -s], [s, c]])
    return rot @ np.diag([1.0, -1.0]) @ rot.T


def sphflow_ratio(stretch: float, h_over_dx: float, angle_deg: float) -> float:
    """MG's dissipation density on the stretched lattice / 2 mu D:D, from sphflow's pair forces."""
    h, D = h_over_dx * DX, _strain(angle_deg)
    r = _offsets(stretch, h)
    xi = np.column_stack([np.arange(len(r)) * 10.0 * h, np.zeros(len(r))])  # pairs far apart from each other
    x = np.concatenate([xi, xi - r])
    v = x @ D.T
    n = len(x)
    volume = stretch * DX * DX / stretch
    rhs = evaluate(x, v, np.full(n, RHO0), np.full(n, RHO0 * volume), Physics(dim=2, h=h, rho0=RHO0, c0=C0, mu=MU),
                   "gaussian", "monaghan_gingold", {"eps": EPS})
    f = RHO0 * volume * rhs.acc_viscous[: len(r)]  # the force on i from its one partner j
    density = 0.5 * np.sum(f * (v[: len(r)] - v[len(r):])) / volume
    return float(density / -(2.0 * MU * np.sum(D * D)))


def closed_form_ratio(stretch: float, h_over_dx: float, angle_deg: float) -> float:
    """The same from the pair formula K mu (u_ij.r_ij) r_ij F / (r^2 + eps h^2), K = 8, written out."""
    h, D = h_over_dx * DX, _strain(angle_deg)
    r = _offsets(stretch, h)
    r2 = (r * r).sum(axis=1)
    F = 2.0 * SIGMA_2D * np.exp(-r2 / h**2) / h**4  # -W'(r)/r
    rdr = np.einsum("na,ab,nb->n", r, D, r)
    return float(0.5 * 8.0 * np.sum(F * rdr**2 / (r2 + EPS * h * h)) / (2.0 * np.sum(D * D)))


CASES = [(s, hdx, a) for s in (1.0, 1.25, 1.5) for hdx in (4 / 3, 2.0, 3.0) for a in (0.0, 45.0)]


@pytest.mark.parametrize("stretch, h_over_dx, angle", CASES)
def test_sphflow_mg_pair_sum_is_the_closed_form_lattice_sum(stretch, h_over_dx, angle):
    assert sphflow_ratio(stretch, h_over_dx, angle) == pytest.approx(closed_form_ratio(stretch, h_over_dx, angle), rel=1e-10)


def test_on_the_square_lattice_the_factor_is_the_known_lattice_anisotropy():
    """s = 1, h/dx = 4/3: 1.0491 along the axes and 0.9325 at 45 degrees (tests/lattice_sums.py's
    Taylor-Green and shear factors, from the moments S4 and S22 of the same lattice)."""
    from lattice_sums import moments

    s4, s22, _ = moments(4 / 3)
    assert sphflow_ratio(1.0, 4 / 3, 0.0) == pytest.approx(2.0 * (s4 - s22), rel=1e-10)
    assert sphflow_ratio(1.0, 4 / 3, 45.0) == pytest.approx(4.0 * s22, rel=1e-10)


def test_the_quadrature_error_grows_with_the_stretch_and_shrinks_with_the_neighbours():
    """Aligned with the stretch, MG's factor at h/dx = 4/3 goes 1.049, 1.092, 1.186 for s = 1, 1.25,
    1.5 (against 45 degrees: 0.933, 0.890, 0.786); the worst error over these stretches and both
    directions falls from 21% at h/dx = 4/3 to 4.9% at 2 and 1.7% at 3. An error of the sum at a
    fixed number of neighbours, not of the resolution: L/dx does not enter."""
    for h_over_dx in (4 / 3, 2.0, 3.0):
        aligned = [sphflow_ratio(s, h_over_dx, 0.0) for s in (1.0, 1.25, 1.5)]
        across = [sphflow_ratio(s, h_over_dx, 45.0) for s in (1.0, 1.25, 1.5)]
        assert aligned == sorted(aligned) and across == sorted(across, reverse=True), h_over_dx
    worst = [max(abs(sphflow_ratio(s, h_over_dx, a) - 1.0) for s in (1.0, 1.25, 1.5) for a in (0.0, 45.0))
             for h_over_dx in (4 / 3, 2.0, 3.0)]
    assert worst == sorted(worst, reverse=True), worst
