"""Fixed dummy wall particles after Adami, Hu & Adams, J. Comput. Phys. 231, 7057 (2012).

Each wall particle w takes, at every right-hand side, a pressure extrapolated from its fluid
neighbours f with the hydrostatic correction of the body force (their eq. 27),

    p_w = [sum_f p_f W_wf + (g - a_w) . sum_f rho_f r_wf W_wf] / sum_f W_wf ,

its density from the equation of state, and for the viscous term (no-slip) the velocity
2 u_w - u~_w, u~_w = sum_f u_f W_wf / sum_f W_wf, so the fluid sees the prescribed wall velocity
u_w at the wall surface (their eq. 22-23). Free slip drops the fluid-wall viscous pairs;
``wall_velocity`` keeps them with the wall particle's own velocity u_w, ``mirrored`` with u~
reflected in the wall (see the option). With
``nonnegative_pressure`` the wall pressure is clamped at zero (see the option). The
continuity and pressure terms use u_w itself. Walls do not move (a_w = 0); a wall may slide
along itself with a constant prescribed velocity (Couette flow).
"""
import math
from typing import Literal

import numpy as np
from numba import njit

from sphflow.plugin import Boundary, Options


class WallOptions(Options):
    slip: Literal["no_slip", "free_slip", "wall_velocity", "mirrored"] = "no_slip"
    """What the viscous term does at the wall: ``no_slip`` (Adami's extrapolated 2 u_w - u~),
    ``free_slip`` (no fluid-wall viscous pairs), ``wall_velocity`` (fluid-wall pairs with the
    wall particle's own velocity u_w), ``mirrored`` (fluid-wall pairs with u~ reflected in the
    wall surface: its tangential part kept, its normal part reversed, the velocity of Colagrossi
    & Landrini's (J. Comput. Phys. 191, 2003) free-slip ghost particles; needs the scene's wall
    normals). ``mirrored`` is free slip for the shear (no tangential difference) that still damps
    a particle's approach to the wall (twice its normal velocity), what free slip lacks: on the
    dam-break impact, with ``nonnegative_pressure``, the surge reaches the far wall at T = 2.647 /
    2.545 / 2.511 at H/dx 20 / 40 / 80 against Buchner's 2.478, where no-slip arrives at 3.22 at
    H/dx 40 (docs/validation/dam_break.md, "Free slip by mirroring").

    Why ``wall_velocity``: it is what the peer codes' dam breaks do. PySPH's WCSPHScheme
    (pysph/sph/scheme.py, get_equations) sums its MomentumEquation, artificial viscosity
    included, over ``sources=all = fluids + solids`` with the solids' own velocity; DualSPHysics'
    dynamic boundaries (JSphCpu.cpp, Interaction_ForcesCpuT: "Interaction Fluid-Bound") call the
    same InteractionForcesFluid on the boundary particles, with their velocity (zero for a fixed
    wall) and the viscosity times ViscoBoundFactor. With Monaghan's artificial viscosity, which
    acts on approaching pairs only, that damps a particle's approach to the wall (what free slip
    lacks: lone particles cross it) and gives a weaker tangential drag than the extrapolated
    no-slip, whose ghost velocity doubles the shear at the wall: at dam-break resolutions the
    operator's equivalent viscosity alpha h c0 / 8 is thousands of times water's, so the
    extrapolated no-slip acts as a floor friction a real floor does not have (docs/validation/
    dam_break.md, the impact's knobs). Measured there, it does not fix the impact case: the surge
    arrives at T = 3.02 (2.95 with ``nonnegative_pressure``) against no-slip's 3.22 and Buchner's
    2.48 at H/dx 40, the walls' viscous pairs still taking 40-55% of the potential energy released
    (the term acts on every approaching fluid-wall pair: the impact and the splash approach the
    walls too)."""
    nonnegative_pressure: bool = False
    """Clamp the extrapolated wall pressure at p_w >= 0 (off by default: Adami's eq. 27 as is).

    Why: where a thin film or a lone particle runs along a wall, the wall particles' pressure is
    extrapolated from it alone and mirrors its pressure; when it rarefies (p < 0) both terms of
    the pressure pair are negative and the wall pulls it in. Measured on the impact case with
    free-slip walls at H/dx 20 (docs/validation/dam_break.md, "the wall defect"): a particle
    with no fluid neighbour running up the far wall swings between p = +25 and -37 kPa, its
    wall neighbours' p_w with it, and is pulled into the wall at the wall's top. On
    cases/dam_break.yaml (no-slip, which ships it) it keeps out the free-surface particles left on
    the left wall (0.63 dx past its surface without it, none with it, at L/dx 40). DualSPHysics
    clamps its boundary particles' density at rho0 for the same reason ("to prevent absorption
    of fluid particles by boundaries", JSphCpu.cpp, the boundary density update)."""


@njit(cache=True)
def wall_pressure(sum_w, sum_wp, sum_rho_g_r, prm):
    """Adami's eq. 27; prm[0] = 1 clamps it at zero (``nonnegative_pressure``)."""
    if sum_w <= 0.0:
        return 0.0  # no fluid within reach: the wall particle takes no part
    p_w = (sum_wp + sum_rho_g_r) / sum_w
    if prm[0] > 0.0 and p_w < 0.0:
        return 0.0
    return p_w


_WALL_VISCOSITY = {"no_slip": "extrapolated", "wall_velocity": "wall", "mirrored": "mirrored", "free_slip": None}


def wall_viscosity(opts):
    return _WALL_VISCOSITY[opts.slip]


def parameters(opts, domain):
    return np.array([1.0 if opts.nonnegative_pressure else 0.0])


def check(opts, domain):
    if not domain.wall_sets:
        raise ValueError("the scene has no wall particles for this handler")


DUMMY_WALL = Boundary(
    name="dummy_wall",
    role="wall",
    options=WallOptions,
    wall_pressure=wall_pressure,
    wall_viscosity=wall_viscosity,
    parameters=parameters,
    check=check,
    reference="Adami, Hu & Adams, J. Comput. Phys. 231, 7057-7075 (2012), eqs. 22-28",
    conformance=({"slip": "free_slip"}, {"slip": "wall_velocity"}, {"slip": "mirrored"}),
)
