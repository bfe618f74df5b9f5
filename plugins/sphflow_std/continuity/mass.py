"""The continuity form of Monaghan (1992):

    drho_i/dt = sum_j m_j u_ij . grad_i W_ij,

the time derivative of the summation density sum_j m_j W_ij, and the energy partner of
Monaghan's symmetric pressure gradient ('monaghan'); m_j = V_j rho_j.
"""
from numba import njit

from sphflow.plugin import Continuity


@njit(cache=True)
def pair(rdotu, fr, rho_i, rho_j, vol_j):
    return vol_j * rho_j * fr * rdotu


@njit(cache=True)
def rate(rho_i, total):
    return total


CONTINUITY = Continuity(name="mass", pair=pair, rate=rate, energy_partner="monaghan",
                        reference="Monaghan, Annu. Rev. Astron. Astrophys. 30, 543 (1992)")
