"""Takeda, Miyama & Sekiya (1994): the viscous term from direct kernel second derivatives.

Not used by the paper sphflow reproduces (Colagrossi et al. 2011); shipped as an example plugin.

    <div V>_i = sum_j V_j [ mu lap_i W_ij u_ji + (lambda + mu) (grad_i grad_i W_ij) . u_ji ],
    grad grad W = W'' e e + (W'/r) (1 - e e),   lap W = W'' + (n - 1) W'/r,   u_ji = u_j - u_i

(PHYSICS.md 1.4, marked there "memory + derived; not verified" against the 1994 paper). It
includes the compressibility (lambda + mu) grad div u term. With fr = W'/r and W'' = d2wdr2,
j's contribution is alpha r_ij + beta u_ij with

    alpha = -(lambda + mu) V_j (W'' - fr) (u_ij . r_ij) / r^2
    beta  = -V_j [ mu W'' + (n mu + lambda) fr ]

(W'' - fr)/r^2 stays finite as r -> 0 for a smooth kernel, so no regularisation is needed.

lambda follows the bulk viscosity zeta: lambda = zeta - 2 mu / n, ``bulk_over_mu`` = zeta / mu, default
0 (the Stokes hypothesis Takeda et al. used: lambda + mu = mu/3 in 3D, 0 in 2D).

Continuous limit with a full support: mu lap u + (lambda + mu) grad div u, (a, b) = (1, 1 + lambda/mu),
dimension-dependent for a fixed zeta, hence declared as a function of the context and options.
Conserves linear momentum only: alpha and beta are symmetric in i, j, but the u_ij part makes the
pair force non-central, so angular momentum is not conserved. Needs d^2W/dr^2 (``uses_d2w``), and
is known to be sensitive to particle disorder (the lattice sum of lap W is not zero off a lattice).
"""
from __future__ import annotations

import numpy as np
from numba import njit
from pydantic import Field

from sphflow.plugin import Options, ViscousOperator


class TakedaOptions(Options):
    bulk_over_mu: float = Field(0.0, ge=0, description="bulk viscosity zeta / mu; 0 = Stokes hypothesis")


def lambda_over_mu(dim: int, opts: TakedaOptions) -> float:
    """lambda / mu = zeta / mu - 2 / n."""
    return opts.bulk_over_mu - 2.0 / dim


@njit(cache=True)
def pair(r2, rdotu, u2, fr, d2wdr2, h, rho_i, rho_j, vol_j, prm):
    # prm = (mu, lambda + mu, n mu + lambda)
    return -prm[1] * vol_j * (d2wdr2 - fr) * rdotu / r2, -vol_j * (prm[0] * d2wdr2 + prm[2] * fr)


def parameters(ctx, opts):
    lam = lambda_over_mu(ctx.dim, opts) * ctx.mu
    return np.array([ctx.mu, lam + ctx.mu, ctx.dim * ctx.mu + lam])


def interior_limit(ctx, opts):
    return (1.0, 1.0 + lambda_over_mu(ctx.dim, opts))


OPERATOR = ViscousOperator(
    name="takeda",
    pair=pair,
    parameters=parameters,
    interior_limit=interior_limit,
    conserves=frozenset({"linear_momentum"}),
    options=TakedaOptions,
    uses_d2w=True,
    reference="Takeda, Miyama & Sekiya, Prog. Theor. Phys. 92 (1994) 939; PHYSICS.md 1.4; not used by the paper",
)
