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

from .checkpoint import Checkpoint
from .compose import Model
from .health import Diverged, HealthMonitor
from .neighbors import NonFinitePositions
from .particles import Particles
from .plugin import Frame
from .rhs import Physics, RightHandSide

REORDER_EVERY = 50  # steps between re-sorts of the particle arrays by cell (memory locality)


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
        self.rhs_fn = right_hand_side(model, n)
        self.integrator = model.integrator(n, dim)
        self.reference = model.scene.reference(case.scene.opts, model.scene_context)
        exact = getattr(model.scene, "reference_at", None)
        self.reference_at = (lambda t: exact(case.scene.opts, model.scene_context, t)) if exact else None

    def rhs(self, t: float, x: np.ndarray, v: np.ndarray, rho: np.ndarray):
        return self.rhs_fn(t, x, v, rho, self.particles.m)

    def velocity_gradient(self) -> np.ndarray:
        P = self.particles
        return self.rhs_fn.velocity_gradient(P.x, P.v, P.rho, P.m)

    def frame(self, t: float) -> Frame:
        """The state at t with the accelerations of one fresh right-hand side."""
        P, m, r = self.particles, self.model, self.rhs_fn
        self.rhs(t, P.x, P.v, P.rho)
        f = m.case.fluid
        return Frame(
            t=t, dim=P.dim, h=m.h, mu=m.mu, rho0=f.rho0, c0=f.c0,
            x=P.x, v=P.v, rho=P.rho, m=P.m, p=r.p, acc=r.acc, acc_viscous=r.acc_viscous,
            drho=r.drho, reference=self.reference, reference_at=self.reference_at,
            _gradient=self.velocity_gradient,
        )

    def dt_limits(self) -> dict[str, float]:
        v = self.particles.v
        vmax = float(np.sqrt((v**2).sum(axis=1).max())) if len(v) else 0.0
        return self.model.dt_limits(vmax, self.rhs_fn.gmax)

    # -----------------------------------------------------------------------------------------
    def run(
        self,
        on_frame: Callable[[Frame, int], None],
        on_step: Callable[[float, int], None] | None = None,
        should_stop: Callable[[], bool] = lambda: False,
        on_checkpoint: Callable[[Checkpoint], None] | None = None,
        resume: Checkpoint | None = None,
    ) -> Outcome:
        """Advance to t_end, calling ``on_frame(frame, index)`` at t = 0, every ``output.every``
        and t_end, and ``on_checkpoint`` just before each frame; ``resume`` restarts from one.

        ``should_stop`` is polled after every step, so a signal ends the run between steps
        and never in the middle of writing a frame."""
        case = self.model.case
        t_end, every = case.time.t_end, case.output.every
        P = self.particles
        if resume is None:
            t, steps, k, index = 0.0, 0, 1, 0
            dt0 = min(self.dt_limits().values())
            box = np.array([P.x.min(axis=0), P.x.max(axis=0)]) if P.n else np.zeros((2, P.dim))
        else:
            t, steps, k, index, dt0, box = (resume.t, resume.steps, resume.next_target, resume.frame_index,
                                            resume.dt0, resume.x0_box)
            P.x, P.v, P.rho, P.m, P.pid = resume.x, resume.v, resume.rho, resume.m, resume.pid
            self.rhs_fn.evaluations = resume.rhs_evaluations

        def emit() -> None:
            nonlocal index
            self.rhs_fn.neighbours.invalidate()  # the same list in a resumed run
            before = self.rhs_fn.evaluations  # a resumed run repeats this frame's evaluation
            frame = self.frame(t)
            if not self.model.forces:
                monitor.check_energy(_mechanical_energy(P, case.fluid.c0, case.fluid.rho0))
            if on_checkpoint is not None:
                on_checkpoint(Checkpoint(t=t, steps=steps, next_target=k, frame_index=index,
                                         rhs_evaluations=before, wall_time_s=0.0,
                                         dt0=dt0, x0_box=box,
                                         x=P.x, v=P.v, rho=P.rho, m=P.m, pid=P.pid, case_yaml=case.to_yaml()))
            on_frame(frame, index)
            index += 1

        try:
            monitor = HealthMonitor(case.fluid.rho0, case.health.max_density_deviation,
                                    case.health.max_extent_growth, box, dt0)
            emit()
            while t < t_end:
                target = min(k * every, t_end)
                dt = _step_towards(min(self.dt_limits().values()), target - t)
                self.integrator.step(t, dt, P.x, P.v, P.rho, self.rhs)
                steps += 1
                t = target if math.isclose(t + dt, target, rel_tol=1e-12, abs_tol=1e-15) else t + dt
                monitor.check(P.x, P.v, P.rho, dt)
                if steps % REORDER_EVERY == 0:
                    P.permute(self.rhs_fn.neighbours.cells.order)
                    self.rhs_fn.neighbours.invalidate()
                if t >= target:
                    k += 1
                    emit()
                if on_step is not None:
                    on_step(t, steps)
                if should_stop():
                    return Outcome("interrupted", f"stopped on request at t = {t:.6g} s, step {steps}", t, steps)
        except (Diverged, NonFinitePositions) as exc:
            if isinstance(exc, NonFinitePositions):
                exc = Diverged("non-finite state", str(exc), "time step too large (lower time.cfl) or a tensile instability")
            return Outcome("diverged", f"{exc} (t = {t:.6g} s, step {steps})", t, steps)
        except KeyboardInterrupt:
            return Outcome("interrupted", f"interrupted at t = {t:.6g} s, step {steps}", t, steps)
        return Outcome("completed", f"reached t = {t:.6g} s in {steps} steps", t, steps)


def _mechanical_energy(P: Particles, c0: float, rho0: float) -> float:
    """E_k + sum m e(rho) with e = c0^2 (ln(rho/rho0) + rho0/rho - 1), the internal energy of the
    linear equation of state: the sum the pressure and continuity terms conserve exactly."""
    elastic = c0 * c0 * (np.log(P.rho / rho0) + rho0 / P.rho - 1.0)
    return float(0.5 * np.sum(P.m[:, None] * P.v * P.v) + np.sum(P.m * elastic))


def right_hand_side(model: Model, n: int) -> RightHandSide:
    """The right-hand side of ``model`` for n particles: exactly the terms the case names."""
    case, dim = model.case, model.dim
    viscous = case.physics.viscous if model.viscous is not None else None
    return RightHandSide(
        n,
        Physics(dim=dim, h=model.h, rho0=case.fluid.rho0, c0=case.fluid.c0, mu=model.mu,
                diffusion=model.density_diffusion),
        kernel=case.discretization.kernel.name,
        viscous=viscous.name if viscous else None,
        viscous_options=viscous.opts if viscous else None,
        forces=[(f, f.parameters(c.opts, dim)) for f, c in zip(model.forces, case.physics.forces)],
    )


def _step_towards(dt: float, remaining: float) -> float:
    """dt shortened so the step lands on the next output time without a sliver step."""
    if remaining <= dt * (1.0 + 1e-9):
        return remaining
    if remaining < 2.0 * dt:
        return 0.5 * remaining
    return dt


def warm_up(model: Model) -> None:
    """Compile (or load from numba's disk cache) the loops ``model`` needs, on two particles.

    A sweep calls this once per distinct model before it starts workers, so the workers load
    the cache instead of compiling the same code side by side."""
    x = np.zeros((2, model.dim))
    x[1, 0] = 0.5 * model.h
    rhs = right_hand_side(model, 2)
    rho, m = np.full(2, model.case.fluid.rho0), np.ones(2)
    rhs(0.0, x, np.zeros_like(x), rho, m)
    rhs.velocity_gradient(x, np.zeros_like(x), rho, m)
