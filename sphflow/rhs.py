"""The SPH right-hand side: neighbour search, the generated pair loop and the body forces.

:class:`RightHandSide` owns its buffers (allocated once) and is what the integrator calls.
:func:`evaluate` runs it once on particles given as arrays, for tests, analysis and
plugin authors checking an operator.
"""
from __future__ import annotations

import importlib
from dataclasses import dataclass

import numpy as np

from . import codegen, registry
from .neighbors import NeighbourList
from .plugin import OperatorContext


@dataclass(frozen=True)
class Physics:
    """The fixed numbers of a right-hand side."""

    dim: int
    h: float
    rho0: float
    c0: float
    mu: float
    diffusion: float = 0.0  # delta h c0 of the density-diffusion term, 0 for none


def _plugin(kind: str, ref: str):
    """(object, target) of a registered name, or of a "module:attribute" target (a plugin
    under test that no distribution registers yet)."""
    if ":" in ref:
        module, attr = ref.split(":", 1)
        return getattr(importlib.import_module(module), attr), ref
    return registry.get(kind, ref), registry.info(kind, ref).target


class RightHandSide:
    def __init__(self, n: int, phys: Physics, kernel: str, viscous: str | None = None,
                 viscous_options=None, forces=()):
        """``kernel`` and ``viscous``: registered names or "module:attribute" targets;
        ``forces``: (Force, prm) pairs."""
        self.phys = phys
        self.kernel, kernel_target = _plugin("kernel", kernel)
        op, viscous_target = _plugin("viscous", viscous) if viscous else (None, None)
        self.loop = codegen.load(codegen.LoopSpec(
            dim=phys.dim,
            kernel_target=kernel_target,
            viscous_target=viscous_target,
            uses_d2w=bool(op and op.uses_d2w),
            density_diffusion=phys.diffusion > 0,
            support=self.kernel.support,
        ))
        ctx = OperatorContext(dim=phys.dim, h=phys.h, mu=phys.mu, rho0=phys.rho0, c0=phys.c0)
        self.vprm = op.parameters(ctx, viscous_options or op.options()) if op else np.zeros(1)
        self.forces = list(forces)
        self.neighbours = NeighbourList(n, phys.dim, self.kernel.support * phys.h, self.loop)
        self.p = np.zeros(n)
        self.vol = np.zeros(n)
        self.drho = np.zeros(n)
        self.acc = np.zeros((n, phys.dim))
        self.acc_viscous = np.zeros((n, phys.dim))
        self.g = np.zeros((n, phys.dim))
        self.npairs = np.zeros(n, np.int64)
        self.evaluations = 0
        self.gmax = 0.0

    def __call__(self, t: float, x, v, rho, m):
        """(dv/dt, drho/dt) at a state; the arrays are overwritten by the next call."""
        ph, nb = self.phys, self.neighbours
        nb.update(x)
        self.loop.rhs(x, v, rho, m, self.vol, self.p, ph.c0**2, ph.rho0, ph.h, self.vprm, ph.diffusion,
                      nb.offsets, nb.nbr, self.drho, self.acc, self.acc_viscous, self.npairs)
        if self.forces:
            self.g[:] = 0.0
            for force, prm in self.forces:
                force.add(x, t, prm, self.g)
            self.acc += self.g
            self.gmax = float(np.sqrt((self.g**2).sum(axis=1).max())) if len(x) else 0.0
        self.evaluations += 1
        return self.acc, self.drho

    def velocity_gradient(self, x, v, rho, m) -> np.ndarray:
        """Renormalised SPH velocity gradient (N, dim, dim), du_a/dx_b."""
        out = np.zeros((x.shape[0], self.phys.dim, self.phys.dim))
        nb = self.neighbours
        nb.update(x)
        self.loop.velocity_gradient(x, v, rho, m, self.phys.h, nb.offsets, nb.nbr, out)
        return out


def evaluate(x, v, rho, m, phys: Physics, kernel: str = "gaussian", viscous: str | None = None,
             viscous_options=None) -> RightHandSide:
    """One right-hand side on the given particles; read ``acc``, ``acc_viscous``, ``drho``."""
    x = np.ascontiguousarray(x, dtype=np.float64)
    rhs = RightHandSide(x.shape[0], phys, kernel, viscous, viscous_options)
    rhs(0.0, x, np.ascontiguousarray(v, dtype=np.float64), np.ascontiguousarray(rho, dtype=np.float64),
        np.ascontiguousarray(m, dtype=np.float64))
    return rhs
