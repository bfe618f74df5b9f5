"""Monaghan's symmetric form of the pressure gradient:

    a_i = -sum_j m_j (p_i / rho_i^2 + p_j / rho_j^2) grad_i W_ij,

the form that follows from the SPH Lagrangian with the summation density (Monaghan 1992; Price
2012). It conserves momentum, and energy with the continuity form
sum_j m_j u_ij . grad_i W_ij ('mass'), its partner: the fluid pairs' pressure power
-(1/2) sum_ij m_i m_j (p_i/rho_i^2 + p_j/rho_j^2) u_ij . grad_i W_ij and the elastic rate
sum_i m_i (p_i/rho_i^2) drho_i cancel. The loop sums rho_i a_i, so the pair returns rho_i times
j's part (m_j = V_j rho_j).
"""
from numba import njit

from sphflow.plugin import PressureGradient


@njit(cache=True)
def pair(p_i, rho_i, p_j, rho_j, vol_j, fr):
    return -rho_i * vol_j * rho_j * (p_i / (rho_i * rho_i) + p_j / (rho_j * rho_j)) * fr


PRESSURE_GRADIENT = PressureGradient(
    name="monaghan",
    pair=pair,
    energy_partner="mass",
    reference="Monaghan, Annu. Rev. Astron. Astrophys. 30, 543 (1992); Price, J. Comput. Phys. 231, 759 "
              "(2012)",
)
