"""Particle shifting between time steps: the fluid rows move, walls never do.

The law is a plugin (``sphflow.shifting``, :class:`sphflow.plugin.Shifting`); its pair pass is
compiled into the case's generated loop module (``#@if SHIFTING``), so it is loaded from
numba's disk cache like the right-hand side, and a case without shifting compiles exactly the
loop it had before. The pass reads the neighbour list of the right-hand side, brought up to
date at the positions the step ended with.

A shift down the concentration gradient pushes surface particles out of the fluid unless its
normal component is removed there. A law that says it treats a free surface
(``Shifting.free_surface``) gets the loop variant that does (``#@if SHIFTING_SURFACE``): a
fluid particle whose kernel sum (fluid and walls) falls below FREE_SURFACE_SUM is on the
surface and stays in place, one within the kernel support of such a particle shifts only along
the surface. For any other law a free surface is refused (``checks.shifting_without_a_free_surface``).
Dummy walls and periodic seams fill the support, a flat free surface half fills it.
"""
from __future__ import annotations

import numpy as np

from ..plugin import ShiftingContext
from .rhs import RightHandSide
from .scheme import Chosen

# Kernel sum below which a fluid particle is taken to be at a free surface. Measured at t = 0,
# Gaussian, h/dx = 4/3: 0.51-0.71 on the surface row of the stretching square, 0.91-0.95 one
# spacing inside it, 0.995 two inside; 1.000001 next to the dummy walls of the channel and the
# cavity and in the periodic box.
FREE_SURFACE_SUM = 0.8


class Shifter:
    """The shifting pass of a run: the law's parameters, its buffers, the loop's two functions."""

    def __init__(self, rhs: RightHandSide, law: Chosen, dx: float):
        self.rhs, self.law = rhs, law
        dim, h, nf = rhs.phys.dim, rhs.phys.h, rhs.n_fluid
        w = getattr(rhs.kernel.w, "py_func", rhs.kernel.w)
        ctx = ShiftingContext(dim=dim, h=h, dx=dx, w_dx=w(dx / h, dim) / h**dim)
        self.prm = np.asarray(law.plugin.parameters(ctx, law.opts), dtype=np.float64)
        self.cap = float(law.plugin.max_shift(law.opts)) * dx
        self.correct = bool(law.plugin.corrects(law.opts))
        self.dr, self.conc = np.zeros((nf, dim)), np.zeros(nf)
        rows = nf if self.correct else 1
        self.du, self.drho = np.zeros((rows, dim)), np.zeros(rows)
        self.lmat, self.linv = np.zeros((rows, dim, dim)), np.zeros((rows, dim, dim))
        self.treats_surface = bool(law.plugin.free_surface(law.opts))
        # 0 inside, 1 within the kernel support of the surface, 2 on it (of the last pass)
        self.zone = np.zeros(nf if self.treats_surface else 0, dtype=np.int8)
        self.normal = np.zeros((nf if self.treats_surface else 0, dim))

    def displacement(self, x, v, rho, m, dt: float) -> np.ndarray:
        """The shifts dr (n_fluid, dim) of the state (x, v, rho, m) of all particles for a step
        dt, the kernel sums ``conc`` and, if the law corrects, the changes of u and rho; nothing
        moves."""
        r, nb, nf = self.rhs, self.rhs.neighbours, self.rhs.n_fluid
        r.update_list(x)
        vf = v[:nf]
        speed_max = float(np.sqrt(np.einsum("ij,ij->i", vf, vf).max())) if nf else 0.0
        args = (x, v, rho, m, r.phys.h, dt, speed_max, self.prm, self.cap, nf, self.correct, nb.offsets, nb.nbr,
                self.dr, self.du, self.drho, self.conc, self.lmat, self.linv)
        if self.treats_surface:
            r.loop.shift_surface(x, rho, m, r.phys.h, nf, FREE_SURFACE_SUM, nb.offsets, nb.nbr, self.conc,
                                 self.normal, self.zone)
            args += (self.normal, self.zone)
        r.loop.shift_displacement(*args)
        return self.dr

    def surface_zone(self, x, v, rho, m) -> np.ndarray:
        """Per fluid row of the state (x, v, rho, m): 0 inside, 1 within the kernel support of the
        free surface, 2 on it (for a law that treats a free surface)."""
        self.displacement(x, v, rho, m, 0.0)
        return self.zone

    def __call__(self, x, v, rho, m, dt: float) -> None:
        """Shift the fluid rows of (x, v, rho) in place after a step of length dt."""
        self.displacement(x, v, rho, m, dt)
        self.rhs.loop.shift_apply(x, v, rho, self.rhs.n_fluid, self.correct, self.dr, self.du, self.drho)
