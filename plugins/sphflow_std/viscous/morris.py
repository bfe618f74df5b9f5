"""Morris, Fox & Zhu (1997) viscous term: the SPH Laplacian of Espanol & Revenga.

a_i = sum_j m_j 2 mu / (rho_i rho_j) (r_ij . grad_i W_ij) / (r^2 + eps h^2) u_ij.
The pair force is along u_ij: linear momentum is conserved, angular momentum is not; its
interior limit is mu lap(u) (PHYSICS.md 1.2).
"""
import numpy as np
from numba import njit

from sphflow.plugin import Options, ViscousOperator


class MorrisOptions(Options):
    eps: float = 0.01  # regularisation of 1/r^2, in units of h^2


@njit(cache=True)
def pair(r2, rdotu, u2, dwdr, d2wdr2, h, rho_i, rho_j, m_j, prm):
    # prm = (2 mu, eps h^2); r_ij . grad_i W = dwdr r
    beta = prm[0] * m_j / (rho_i * rho_j) * dwdr * np.sqrt(r2) / (r2 + prm[1])
    return 0.0, beta


def parameters(ctx, opts):
    return np.array([2.0 * ctx.mu, opts.eps * ctx.h * ctx.h])


OPERATOR = ViscousOperator(
    name="morris",
    pair=pair,
    parameters=parameters,
    interior_limit=(1.0, 0.0),
    conserves=frozenset({"linear_momentum"}),
    options=MorrisOptions,
    reference="Morris, Fox & Zhu, J. Comput. Phys. 136 (1997) 214; PHYSICS.md 1.2",
)
