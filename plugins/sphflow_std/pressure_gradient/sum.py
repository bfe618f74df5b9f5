"""The sum form of the pressure gradient, the paper's (PHYSICS.md 2):

    a_i = -(1/rho_i) sum_j (p_i + p_j) V_j grad_i W_ij,

antisymmetric in i, j (momentum is conserved) and the energy partner of the continuity form
rho_i sum_j V_j u_ij . grad_i W_ij ('volume'). Written as the loop wrote it inline before it
was a plugin, operation for operation, so every number stays bit-identical.
"""
from numba import njit

from sphflow.plugin import PressureGradient


@njit(cache=True)
def pair(p_i, rho_i, p_j, rho_j, vol_j, fr):
    return -(p_i + p_j) * vol_j * fr


PRESSURE_GRADIENT = PressureGradient(
    name="sum",
    pair=pair,
    energy_partner="volume",
    reference="Colagrossi et al., Phys. Rev. E 84, 026705 (2011), eq. II.1; Colagrossi & Landrini, J. Comput. Phys. "
              "191, 448 (2003)",
)
