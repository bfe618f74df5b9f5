"""The energy budget's physics: its terms and their rates on a frame's fields, when a pressure
gradient and a continuity term exchange E_k and E_el exactly (energy partners), and the units of
energies and powers. numpy only: :mod:`sphflow.plugin`'s Frame, compose and the simulation read it.
"""
from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from ..plugin import Continuity, PressureGradient


def energy_partners(pressure_gradient: PressureGradient, continuity: Continuity) -> bool:
    """Whether the two exchange E_k and E_el exactly on the fluid pairs: either declares the other
    (a third party's pressure gradient may pair with a built-in continuity form)."""
    return pressure_gradient.energy_partner == continuity.name or continuity.energy_partner == pressure_gradient.name


BUDGET_TERMS = ("viscous_power_fluid", "wall_viscous_power", "wall_pressure_power", "wall_elastic_rate",
                "diffusion_elastic_rate", "body_power")


def budget_rates(m, v, p, rho, acc_viscous, acc_body=None, acc_wall_pressure=None, acc_wall_viscous=None,
                 drho_wall=None, drho_diffusion=None) -> np.ndarray:
    """The terms of d(E_k + E_el)/dt in the order of BUDGET_TERMS (a part that is None is 0).

    With a pressure gradient and a continuity term that are energy partners (each plugin
    declares its own, :func:`energy_partners`; e.g. the sum form -(1/rho_i) sum_j (p_i + p_j)
    V_j grad_i W_ij with rho_i sum_j V_j u_ij . grad_i W_ij, or Monaghan's symmetric form with
    sum_j m_j u_ij . grad_i W_ij) over the same pairs, a fluid-fluid pair's pressure power and
    elastic rate sum m (p / rho^2) drho cancel, so these are all of it: fluid-pair viscous
    power, the wall pairs' viscous and pressure power and elastic rate (continuity with the
    wall's own velocity), density diffusion's elastic rate, the body forces' power. For forms
    that are not partners the fluid pairs' exchange is what ``rate_identity_residual`` shows."""
    def power(acc):
        return 0.0 if acc is None else float(np.sum(m[:, None] * v * acc))

    def elastic(drho):
        return 0.0 if drho is None else float(np.sum(m * p / rho**2 * drho))

    wall_viscous = power(acc_wall_viscous)
    return np.array([power(acc_viscous) - wall_viscous, wall_viscous, power(acc_wall_pressure), elastic(drho_wall),
                     elastic(drho_diffusion), power(acc_body)])


def energy_units(dim: int) -> str:
    """Units of an energy per unit of the missing depth (J in 3D, J m-1 in 2D, J m-2 in 1D)."""
    return "J" if dim == 3 else f"J m-{3 - dim}"


def power_units(dim: int) -> str:
    return "W" if dim == 3 else f"W m-{3 - dim}"
