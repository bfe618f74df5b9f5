"""The continuity form of the paper (PHYSICS.md 2):

    drho_i/dt = rho_i sum_j V_j u_ij . grad_i W_ij,

the energy partner of the sum form of the pressure gradient ('sum'). Written as the loop wrote
it inline before it was a plugin, operation for operation, so every number stays bit-identical.
"""
from numba import njit

from sphflow.plugin import Continuity


@njit(cache=True)
def pair(rdotu, fr, rho_i, rho_j, vol_j):
    return vol_j * fr * rdotu


@njit(cache=True)
def rate(rho_i, total):
    return rho_i * total


CONTINUITY = Continuity(name="volume", pair=pair, rate=rate, energy_partner="sum",
                        reference="Colagrossi et al., Phys. Rev. E 84, 026705 (2011), eq. II.1")
