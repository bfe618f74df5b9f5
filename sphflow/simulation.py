"""Simulation: the composed model's particles, right-hand side and time loop.

The right-hand side is one call into the generated pair loop (continuity, pressure, viscous
term, density diffusion) plus the body forces the case names; the integrator plugin calls
it once per stage. Output frames are taken at exact multiples of ``output.every``: the step
before a frame is shortened to land on it, so runs of a sweep share their sample times.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np

from . import codegen
from .compose import Model
from .health import Diverged, HealthMonitor
from .neighbors import CellList, DomainTooLarge
from .particles import Particles
from .plugin import Frame

REORDER_EVERY = 10  # steps between re-sorts of the particle arrays by cell


@dataclass
class Outcome:
    status: str  # completed | diverged | interrupted
    message: str
    t: float
    steps: int


class Simulation:
    def __init__(self, model: Model):
        self.model = model
        case = model.case
        init = model.scene.build(case.scene.opts, model.scene_context)
        self.particles = Particles.from_arrays(init.x, init.v, init.rho, init.m)
        n, dim = self.particles.n, model.dim
        self.loop = codegen.load(
            codegen.LoopSpec(
                dim=dim,
                kernel_target=model.targets["kernel"],
                viscous_target=model.targets.get("viscous"),
                uses_d2w=bool(model.viscous and model.viscous.uses_d2w),
                density_diffusion=model.density_diffusion > 0,
                support=model.kernel.support,
            )
        )
        self.cells = CellList(n, dim, model.kernel.support * model.h)
        self.p = np.zeros(n)
        self.drho = np.zeros(n)
        self.acc = np.zeros((n, dim))
        self.acc_viscous = np.zeros((n, dim))
        self.g = np.zeros((n, dim))
        self.npairs = np.zeros(n, np.int64)
        self.vprm = (
            model.viscous.parameters(model.operator_context, case.physics.viscous.opts)
            if model.viscous is not None
            else np.zeros(1)
        )
        self.forces = [(f, f.parameters(c.opts, dim)) for f, c in zip(model.forces, case.physics.forces)]
        self.integrator = model.integrator(n, dim)
        self.reference = model.scene.reference(case.scene.opts, model.scene_context)
        self.rhs_evaluations = 0
        self.gmax = 0.0

    # -----------------------------------------------------------------------------------------
    def rhs(self, t: float, x: np.ndarray, v: np.ndarray, rho: np.ndarray):
        """(dv/dt, drho/dt) at a state; the arrays are reused by the next call."""
        f, m = self.model.case.fluid, self.model
        self.cells.build(x)
        c = self.cells
        self.loop.rhs(
            x, v, rho, self.particles.m, self.p, f.c0**2, f.rho0, m.h, self.vprm, m.density_diffusion,
            c.start, c.order, c.coord, c.shape, self.drho, self.acc, self.acc_viscous, self.npairs,
        )
        if self.forces:
            self.g[:] = 0.0
            for force, prm in self.forces:
                force.add(x, t, prm, self.g)
            self.acc += self.g
            self.gmax = float(np.sqrt((self.g**2).sum(axis=1).max())) if len(x) else 0.0
        self.rhs_evaluations += 1
        return self.acc, self.drho

    def velocity_gradient(self) -> np.ndarray:
        P = self.particles
        out = np.zeros((P.n, P.dim, P.dim))
        self.cells.build(P.x)
        c = self.cells
        self.loop.velocity_gradient(P.x, P.v, P.rho, P.m, self.model.h, c.start, c.order, c.coord, c.shape, out)
        return out

    def frame(self, t: float) -> Frame:
        """The state at t with the accelerations of one fresh right-hand side."""
        P, m = self.particles, self.model
        self.rhs(t, P.x, P.v, P.rho)
        f = m.case.fluid
        return Frame(
            t=t, dim=P.dim, h=m.h, mu=m.mu, rho0=f.rho0, c0=f.c0,
            x=P.x, v=P.v, rho=P.rho, m=P.m, p=self.p, acc=self.acc, acc_viscous=self.acc_viscous,
            drho=self.drho, reference=self.reference, _gradient=self.velocity_gradient,
        )

    def dt_limits(self) -> dict[str, float]:
        v = self.particles.v
        vmax = float(np.sqrt((v**2).sum(axis=1).max())) if len(v) else 0.0
        return self.model.dt_limits(vmax, self.gmax)

    # -----------------------------------------------------------------------------------------
    def run(
        self,
        on_frame: Callable[[Frame], None],
        on_step: Callable[[float, int], None] | None = None,
    ) -> Outcome:
        """Advance to t_end, calling ``on_frame`` at t = 0, every ``output.every`` and t_end."""
        case = self.model.case
        t_end, every = case.time.t_end, case.output.every
        P = self.particles
        t, steps, k = 0.0, 0, 1
        try:
            on_frame(self.frame(0.0))
            dt0 = min(self.dt_limits().values())
            monitor = HealthMonitor(case.fluid.rho0, case.health.max_density_deviation,
                                    case.health.max_extent_growth, P.x, dt0)
            while t < t_end:
                target = min(k * every, t_end)
                dt = _step_towards(min(self.dt_limits().values()), target - t)
                self.integrator.step(t, dt, P.x, P.v, P.rho, self.rhs)
                steps += 1
                t = target if math.isclose(t + dt, target, rel_tol=1e-12, abs_tol=1e-15) else t + dt
                monitor.check(P.x, P.v, P.rho, dt)
                if steps % REORDER_EVERY == 0:
                    P.permute(self.cells.order)
                if t >= target:
                    on_frame(self.frame(t))
                    k += 1
                if on_step is not None:
                    on_step(t, steps)
        except (Diverged, DomainTooLarge) as exc:
            if isinstance(exc, DomainTooLarge):
                exc = Diverged("extent", str(exc), "particles ejected by an unstable step (lower time.cfl)")
            return Outcome("diverged", f"{exc} (t = {t:.6g} s, step {steps})", t, steps)
        except KeyboardInterrupt:
            return Outcome("interrupted", f"interrupted at t = {t:.6g} s, step {steps}", t, steps)
        return Outcome("completed", f"reached t = {t:.6g} s in {steps} steps", t, steps)


def _step_towards(dt: float, remaining: float) -> float:
    """dt shortened so the step lands on the next output time without a sliver step."""
    if remaining <= dt * (1.0 + 1e-9):
        return remaining
    if remaining < 2.0 * dt:
        return 0.5 * remaining
    return dt
