"""The difference form of the pressure gradient, for runs with a background pressure:

    a_i = -(1/rho_i) sum_j (p_j - p_i) V_j grad_i W_ij.

A uniform pressure gives no force at all (p_j - p_i = 0 exactly), so the Tait law's background
pressure p_b, which the sum form turns into a force 2 p_b sum_j V_j grad_i W_ij wherever the
particles are not on a lattice, leaves the motion alone. The price: the pair force is not
antisymmetric, so neither momentum nor energy is conserved, and no continuity form is its
energy partner (the budget's rate identity then holds the fluid pairs' exchange); at a free
surface the pressure of the missing neighbours is not replaced by p = 0 either.
"""
from numba import njit

from sphflow.plugin import PressureGradient


@njit(cache=True)
def pair(p_i, rho_i, p_j, rho_j, vol_j, fr):
    return -(p_j - p_i) * vol_j * fr


PRESSURE_GRADIENT = PressureGradient(
    name="difference",
    pair=pair,
    energy_partner="",  # none: the pair force is not antisymmetric
    reference="the zero-order consistent SPH gradient; an example term of a third-party distribution",
)
