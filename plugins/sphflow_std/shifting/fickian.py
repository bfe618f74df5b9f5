"""Fickian particle shifting (Lind, Xu, Stansby & Rogers, J. Comput. Phys. 231, 1499, 2012;
Skillen, Lind, Stansby & Rogers, CMAME 265, 163, 2013): particles diffuse down the gradient of
their own concentration C_i = sum_j V_j W_ij, dr_i = -D_i grad C_i.

Why: a lattice start stretched by a flow (the Taylor-Green vortex's stagnation points) leaves
gaps and clusters on which the kernel sums lose their consistency; moving particles from
clusters into gaps restores a nearly uniform arrangement, so the sums stay near their lattice
values. grad C_i is weighted by Monaghan's tensile factor, as Lind et al. do,
grad C_i = sum_j [1 + R (W_ij / W(dx))^n] V_j grad_i W_ij: pairs closer than dx repel more,
which keeps particles from pairing up.

D_i = A h U dt, with U = max |u| of the fluid (``speed: maximum``) or |u_i| (``speed:
particle``, Lind's form with A = 2). Sun, Colagrossi, Marrone & Zhang's (CMAME 315, 2017)
delta+-SPH D = CFL Ma (2h)^2 is ``maximum`` with A = 4, since CFL Ma = dt max|u| / h for
dt = CFL h / c0. Both scale with the distance the flow carries a particle in a step, so the
shift per unit time does not depend on the time step. D is also capped at ``max_diffusion`` h^2:
iterating the pass on a perturbed periodic lattice (0.05 dx) at fixed D, the spread of the
kernel sums falls for D/h^2 <= 0.5, creeps back up at 0.7-1.0 and grows to 0.1 in ten passes
at 1.5 (measured, L/dx = 20, Gaussian, h/dx = 4/3), so 0.4 keeps a margin; the Taylor-Green
case at cfl 0.5 and Ma 0.1 has D/h^2 = 0.045 A, below it.

The defaults A = 8, R = 0.5 are the measured need of the Taylor-Green vortex (Re 100, MG,
h/dx = 4/3, RK4): E_k error at 0.5 s at L/dx = 30 is -0.76 without shifting, -0.32 with Sun's
A = 4, R = 0.2, -0.58 with R = 0, -0.063 with A = 10, R = 0.2, -0.083 with A = 4, R = 0.5 and
-0.020 with A = 8, R = 0.5 (at L/dx = 20, 25, 40: -0.002, +0.017, +0.003). The tensile term
matters most, which points at particles pairing under the vortex's negative pressure (the
tensile instability), which the plain concentration gradient resists weakly. ``speed:
particle`` leaves the particles at a stagnation point in place, where the lattice is stretched
most (A = 10, R = 0.2 at L/dx = 25: -0.047 on |u_i|, +0.007 on max |u|). A uniform D (``maximum``) with no cap
reached conserves the volume centroid, sum_i V_i dr_i = 0, since the pair terms are
antisymmetric in i, j.

The cap |dr| <= max_shift dx (Lind et al. limit a shift to a fraction of the spacing) only
binds where grad C is large: a free surface, or a particle pushed against a wall.

A free surface: at a surface grad C is the truncation of the kernel's support and points into
the fluid, so -D grad C would push the surface particles out. With ``free_surface: true`` the
core leaves the surface particles in place and removes the shift's normal component in the
band within the kernel support of them (Lind et al. 2012, section 3; Sun et al. 2017's
delta+-SPH); without it a case with a free surface is refused (sphflow/loop/shifting.py).
"""
from typing import Literal

import numpy as np
from numba import njit
from pydantic import Field

from sphflow.plugin import Options, Shifting


class FickianOptions(Options):
    A: float = Field(8.0, ge=0, description="D = A h U dt (Sun et al. 2017: A = 4 with speed: maximum; Lind et al. "
                                            "2012: A = 2 with speed: particle)")
    speed: Literal["particle", "maximum"] = Field("maximum", description="U in D: max |u| of the fluid (Sun et al.) "
                                                                         "or |u_i| (Lind)")
    R: float = Field(0.5, ge=0, le=1, description="tensile weight R of [1 + R (W_ij / W(dx))^n] (Lind, Sun: 0.2); 0 "
                                                  "for plain grad C")
    n: int = Field(4, ge=1, le=8, description="tensile exponent n (whole: a product, not a pow, in the pair loop)")
    max_diffusion: float = Field(0.4, gt=0, le=0.5, description="largest D, in units of h^2 (stability of the pass)")
    max_shift: float = Field(0.1, gt=0, le=0.5, description="largest shift in one step, in units of dx")
    correct: bool = Field(True, description="carry u and rho to the shifted position to first order")
    free_surface: bool = Field(False, description="treat a free surface: no shift on it, none across it within "
                                                  "the kernel support of it (Lind et al. 2012, Sun et al. 2017)")


@njit(cache=True)
def pair(w, fr, vol_j, prm):
    # prm = (A h, speed is max, R, n, 1 / W(dx), max_diffusion h^2)
    ratio, power = w * prm[4], 1.0
    for _ in range(int(prm[3])):
        power *= ratio
    return vol_j * fr * (1.0 + prm[2] * power)


@njit(cache=True)
def coefficient(speed_i, speed_max, dt, prm):
    return min(prm[0] * (speed_max if prm[1] > 0.0 else speed_i) * dt, prm[5])


def parameters(ctx, opts):
    return np.array([opts.A * ctx.h, float(opts.speed == "maximum"), opts.R, opts.n, 1.0 / ctx.w_dx,
                     opts.max_diffusion * ctx.h**2])


SHIFTING = Shifting(
    name="fickian",
    pair=pair,
    coefficient=coefficient,
    parameters=parameters,
    max_shift=lambda opts: opts.max_shift,
    corrects=lambda opts: opts.correct,
    free_surface=lambda opts: opts.free_surface,
    options=FickianOptions,
    reference="Lind, Xu, Stansby & Rogers, J. Comput. Phys. 231, 1499 (2012); Skillen et al., CMAME 265, 163 (2013); "
              "Sun et al., CMAME 315, 25 (2017)",
)
