"""Every refusal of a composed model: what makes a valid case one that cannot run sensibly.

:func:`check` runs :data:`CHECKS` in order, each a function ``(model, start)`` that raises a
located :class:`CaseError` (exit 2). :func:`sphflow.model.compose.compose` calls it last, so a composed
Model is one that will run, and ``sphflow validate``, ``sphflow run`` and ``sphflow sweep``
(which composes every run before the first starts) refuse exactly the same cases with the same
message. Most checks read only the model; those about the initial particles (a wall moving
through itself, shifting at a free surface, a body force along a periodic axis) read ``start``,
which builds the scene's particles, and for the free-surface check the case's pair loop, on first
use and once; a case none of them applies to builds nothing. The refusals compose itself raises
are those without which it has no model to check: the scene refusing its options or its count,
a periodic handler refusing its period (``compose._scene_numbers``, ``compose._boundaries``).
"""
from __future__ import annotations

import math
from functools import cached_property
from typing import TYPE_CHECKING, Callable

import numpy as np

from . import registry
from .sizing import MIN_KERNEL_SUM, VERLET_SKIN, best_kernel_sum, h_over_dx, min_resolution, physical_memory
from ..case.messages import refuse
from ..errors import CaseError
from ..loop.particles import Particles

if TYPE_CHECKING:
    from .compose import Model
    from ..plugin import InitialState
    from ..loop.shifting import Shifter

# At most this many time steps to t_end. With dt >= t_end / 1e9 at the start, the health check
# of a collapsing step (dt < 1e-6 dt0, run/health.py) fires while dt >= 1e-15 t_end, i.e. while
# t + dt still exceeds t in float64 (its spacing near t_end is 2.2e-16 t_end): the clock
# always advances, so a run cannot spin in place. 1e9 steps are also more than any run on
# one machine finishes (at 10 us a step, three hours even for a handful of particles).
MAX_STEPS = 10**9
# Frames may be closer than a time step (each step is then shortened to land on them), but not
# by more than this factor: shortened steps below 1e-6 dt0 would read as a collapsing step.
MIN_EVERY_OVER_DT = 1e-5
class Start:
    """The initial state the particle checks read, each part built on first use and once."""

    def __init__(self, model: Model):
        self.model = model

    @cached_property
    def scene(self) -> InitialState:
        m = self.model
        return m.scene.build(m.case.scene.opts, m.scene_context)

    @cached_property
    def particles(self) -> Particles:
        return Particles.from_sets(self.scene.sets)

    @cached_property
    def shifter(self) -> Shifter:
        """The case's shifting pass on its own right-hand side (loads the pair loop, hence numba)."""
        from ..loop.shifting import Shifter
        from ..run.simulation import right_hand_side

        P = self.particles
        return Shifter(right_hand_side(self.model, P.n, P.n_fluid, P.wall_normal), self.model.shifting,
                       self.model.dx)


# ---------------------------------------------------------------------------------------------
# the model's plugins and the scene


def kernel_fits_dimension(model: Model, start: Start) -> None:
    k = model.kernel.plugin
    if model.dim not in k.dims:
        raise refuse(model.case, "discretization.kernel", f"'{model.kernel.name}' supports dims {k.dims}, "
                                                          f"the scene is {model.dim}D")


def kernel_is_wide_enough(model: Model, start: Start) -> None:
    k, ratio = model.kernel.plugin, h_over_dx(model.case, model.kernel.plugin, model.scene, model.dx)
    if ratio < k.min_h_over_dx:
        scaled = model.case.discretization.h_scaling is not None
        raise refuse(model.case, "discretization.h_scaling" if scaled else "discretization.h_over_dx",
                     f"{'h/dx scaled to ' * scaled}{ratio:g} is too small for '{model.kernel.name}' (support "
                     f"{k.support:g}h): use at least {k.min_h_over_dx:.3g}")


def required_plugins(model: Model, start: Start) -> None:
    """A scene built in equilibrium with a body force runs only with that same force; one whose
    reference assumes a boundary handler's options (a no-slip bottom) only with those."""
    case = model.case
    for hook, key, what in (("required_forces", "forces", "is in equilibrium with the body force"),
                            ("required_boundaries", "boundaries", "gives its reference for the boundary handler")):
        required = getattr(model.scene, hook, lambda opts: {})(case.scene.opts)
        named = {p.name: p.opts.model_dump() for p in getattr(case.physics, key)}
        for name, options in required.items():
            if named.get(name) is None or any(named[name].get(k) != v for k, v in options.items()):
                want = ", ".join([f"name: {name}"] + [f"{k}: {v!r}" for k, v in options.items()])
                raise refuse(case, f"physics.{key}", f"scene '{case.scene.name}' {what} {{{want}}}; add it to "
                                                     f"physics.{key} (found {named or 'none'})")


def viscosity(model: Model, start: Start) -> None:
    """An inviscid case (fluid.nu = 0) runs only in a scene that does not declare it needs a
    viscosity (``requires_viscosity``: why, e.g. a Reynolds number or an exact viscous solution)."""
    case, why = model.case, getattr(model.scene, "requires_viscosity", None)
    if case.fluid.nu == 0 and why:
        raise refuse(case, "fluid.nu", f"0 (inviscid), but scene '{case.scene.name}' needs a viscosity: {why}; "
                                       f"give fluid.nu > 0")


def diagnostics_hooks(model: Model, start: Start) -> None:
    """A diagnostic runs only in a scene that provides the hooks it reads."""
    case = model.case
    for d in model.diagnostics:
        hooks = ["reference_at"] * bool(getattr(d.plugin, "needs_reference", False))
        for hook in hooks + list(getattr(d.plugin, "scene_fields", ())) + list(getattr(d.plugin, "scene_data", ())):
            if not hasattr(model.scene, hook):
                raise refuse(case, "output.diagnostics", f"'{d.name}' needs the scene's {hook}, which scene "
                                                         f"'{case.scene.name}' does not provide")


def diagnostics_accept_the_case(model: Model, start: Start) -> None:
    """A diagnostic's options that do not fit the case (e.g. probe points of another dimension):
    its ``variables(dim, opts)`` raises ValueError, which refuses the case before the run starts."""
    for i, d in enumerate(model.diagnostics):
        try:
            d.plugin.variables(model.dim, d.opts)
        except ValueError as exc:
            raise refuse(model.case, f"output.diagnostics.{i}", f"'{d.name}': {exc}") from None


def one_handler_per_role(model: Model, start: Start) -> None:
    for role in ("wall", "periodic"):
        chosen = [b for b in model.boundaries if b.plugin.role == role]
        if len(chosen) > 1:
            raise refuse(model.case, "physics.boundaries", f"{len(chosen)} {role} handlers "
                                                           f"({', '.join(b.name for b in chosen)}); name one")


def walls_have_a_handler(model: Model, start: Start) -> None:
    if model.wall_sets and model.wall is None:
        installed = [n for n in registry.names("boundary") if registry.get("boundary", n).role == "wall"]
        raise refuse(model.case, "physics.boundaries",
                     f"scene '{model.case.scene.name}' has walls ({', '.join(model.wall_sets)}) and the case names "
                     f"no wall handler; add one of: {', '.join(installed) or 'none installed'}")


def periods_match_the_scene(model: Model, start: Start) -> None:
    case, dim = model.case, model.dim
    periodic = [i for i, b in enumerate(model.boundaries) if b.plugin.role == "periodic"]
    scene_period = tuple(getattr(model.scene, "period", lambda o: (0.0,) * dim)(case.scene.opts))
    for axis, (want, have) in enumerate(zip(scene_period, model.period)):
        if not math.isclose(want, have, rel_tol=1e-12, abs_tol=0.0) and (want > 0 or have > 0):
            where = f"physics.boundaries.{periodic[0]}" if periodic else "physics.boundaries"
            raise refuse(case, where, f"scene '{case.scene.name}' is periodic along {'xyz'[axis]} with period "
                                      f"{want:g} m, the case gives {have:g} m" if want > 0 else
                                      f"axis {'xyz'[axis]} is periodic in the case but not in scene '{case.scene.name}'")


# ---------------------------------------------------------------------------------------------
# sizes: memory, particles for the kernel, steps (the numbers from sizing.py)


def memory(model: Model, start: Start) -> None:
    n, res = model.n_particles, model.case.discretization.resolution
    need, ram = model.memory_estimate() + model.neighbour_list_bytes(), physical_memory()
    if ram is not None and need > ram:
        raise refuse(model.case, "discretization.resolution",
                     f"{res} gives {n} particles, which need about {need / 2**30:.3g} GiB, more than this "
                     f"machine's {ram / 2**30:.3g} GiB")


def enough_particles(model: Model, start: Start) -> None:
    kernel, n, res = model.kernel.plugin, model.n_particles, model.case.discretization.resolution
    ratio = h_over_dx(model.case, kernel, model.scene, model.dx)
    best = best_kernel_sum(kernel, model.dim, ratio, n)
    if best < MIN_KERNEL_SUM:
        low = min_resolution(model, ratio)
        hint = f"use at least {low}" if low else "raise it or lower discretization.h_over_dx"
        raise refuse(model.case, "discretization.resolution",
                     f"{res} gives {n} particle{'s' * (n != 1)}, too few for the {kernel.name} kernel at h/dx = "
                     f"{ratio:.4g}: however they are placed, none fills half of its support (kernel sum at best "
                     f"{best:.2f}; a particle on a flat free surface has 0.5); {hint}")


def frames_not_too_close(model: Model, start: Start) -> None:
    binding, dt = model.largest_step()
    every = model.case.output.every
    if every < MIN_EVERY_OVER_DT * dt:
        raise refuse(model.case, "output.every", f"{every:g} s is shorter than {MIN_EVERY_OVER_DT:g} of a time step "
                                                 f"(the {binding} limit, {dt:.3g} s); record less often")


def bounded_steps(model: Model, start: Start) -> None:
    binding, dt = model.largest_step()
    t_end, every = model.case.time.t_end, model.case.output.every
    steps = model.least_steps()
    if steps > MAX_STEPS:
        why = f"the {binding} limit" if dt <= every else "output.every"
        raise refuse(model.case, "time.t_end", f"{t_end:g} s needs at least {steps:.3g} steps of at most "
                                               f"{min(dt, every):.3g} s ({why}); at most {MAX_STEPS:.0e} steps are allowed")


def kernel_within_the_body(model: Model, start: Start) -> None:
    """A kernel support radius larger than the body (``scene.extent``: its size along each axis,
    periodic axes aside) reaches past both of its sides from every particle: nothing in the body is
    resolved, and the run only looks like a result (at h/dx = 10 the square's E_k was 68% off)."""
    case, scene = model.case, model.scene
    if not hasattr(scene, "extent"):
        return
    radius = model.kernel.plugin.support * model.h
    sizes = [(size, axis) for axis, size in enumerate(scene.extent(case.scene.opts)) if model.period[axis] == 0]
    if not sizes:
        return
    size, axis = min(sizes)
    if radius > size:
        res = case.discretization.resolution
        raise refuse(case, "discretization.h_over_dx",
                     f"the {model.kernel.name} kernel's support radius {model.kernel.plugin.support:g} h = "
                     f"{radius:.4g} m (h/dx = {model.h / model.dx:.4g}, dx = {model.dx:.4g} m) is larger than the "
                     f"body, {size:.4g} m along {'xyz'[axis]}: it reaches past both sides from every particle, so "
                     f"nothing inside is resolved; lower discretization.h_over_dx or raise "
                     f"discretization.resolution to at least {math.ceil(res * radius / size)}")


# ---------------------------------------------------------------------------------------------
# boundaries, output intervals, forces


def handlers_accept_the_domain(model: Model, start: Start) -> None:
    """Each boundary handler's own check of its options against the domain."""
    for i, b in enumerate(model.boundaries):
        if b.plugin.check is not None:
            try:
                b.plugin.check(b.opts, model.domain)
            except ValueError as exc:
                raise refuse(model.case, f"physics.boundaries.{i}", str(exc)) from None


def walls_thick_enough(model: Model, start: Start) -> None:
    case = model.case
    layers = getattr(model.scene, "wall_layers", lambda o: None)(case.scene.opts) if model.wall_sets else None
    if layers is not None and layers < model.wall_layers:
        raise refuse(case, "scene", f"walls of {layers} particle layer{'s' * (layers != 1)} are thinner than the "
                                    f"kernel support ({model.kernel.plugin.support:g} h = {model.wall_layers} layers at "
                                    f"h/dx = {model.h / model.dx:.4g}): fluid next to them would miss neighbours; use "
                                    f"at least {model.wall_layers}")


def periods_hold_the_kernel(model: Model, start: Start) -> None:
    reach = 3.0 * model.kernel.plugin.support * model.h * (1.0 + VERLET_SKIN)
    for axis, p in enumerate(model.period):
        if 0 < p < reach:
            raise refuse(model.case, "physics.boundaries", f"the period {p:g} m along {'xyz'[axis]} is shorter than "
                                                           f"three kernel supports with skin ({reach:.3g} m); raise "
                                                           f"discretization.resolution or the period")


def forces_fit_the_scene(model: Model, start: Start) -> None:
    """A force's options must fit the scene (gravity: one entry of g per axis)."""
    for i, f in enumerate(model.forces):
        try:
            f.plugin.parameters(f.opts, model.dim)
        except ValueError as exc:
            raise refuse(model.case, f"physics.forces.{i}", str(exc)) from None


# ---------------------------------------------------------------------------------------------
# the initial particles (built by ``start`` when a check needs them)


def walls_slide_along_themselves(model: Model, start: Start) -> None:
    """A wall may slide along itself, not move through itself."""
    if model.wall_sets:
        moving_walls_are_tangent(start.scene.walls, model)


def moving_walls_are_tangent(walls: dict, model: Model) -> None:
    """CaseError for a wall set of ``walls`` whose velocity has a component along its normal."""
    for name, wall in walls.items():
        v = np.asarray(wall.v, dtype=float).reshape(len(wall.m), -1)
        if not np.any(v):
            continue
        if wall.normal is None:
            raise CaseError(f"scene '{model.case.scene.name}': wall '{name}' moves but gives no normal to check "
                            f"that it moves along itself")
        normal = np.asarray(wall.normal, dtype=float).reshape(v.shape)
        across = np.abs(np.einsum("ij,ij->i", v, normal))
        if across.max() > 1e-9 * max(np.abs(v).max(), 1e-300):
            raise CaseError(f"{model.case.where('scene')}key 'scene': wall '{name}' moves with a velocity that is "
                            f"not tangent to it (normal component {across.max():.3g} m/s); dummy walls do not "
                            f"move, they may only slide along themselves")


def mirroring_walls_have_normals(model: Model, start: Start) -> None:
    """A wall handler that mirrors the fluid's velocity in the wall reads every wall particle's
    unit normal from the scene."""
    wall = model.wall
    if wall is None or wall.plugin.viscous_velocity(wall.opts) != "mirrored":
        return
    normal, scene = start.particles.wall_normal, model.case.scene.name
    if normal is None:
        raise refuse(model.case, "physics.boundaries",
                     f"'{wall.name}' mirrors the fluid's velocity in the wall and needs every wall particle's unit "
                     f"normal, which scene '{scene}' does not give")
    length = np.linalg.norm(normal, axis=1)
    if np.any(np.abs(length - 1.0) > 1e-9):
        raise refuse(model.case, "physics.boundaries",
                     f"'{wall.name}' mirrors the fluid's velocity in the wall and needs unit normals; scene '{scene}' "
                     f"gives normals of length {length.min():.3g} to {length.max():.3g}")


def shifting_integrator_resets(model: Model, start: Start) -> None:
    """Shifting changes the state between steps: an integrator whose carried-over data (a
    first-same-as-last slope) would be stale after it must be able to reset it."""
    if model.shifting is None:
        return
    integrator = model.integrator.plugin(start.particles.n_fluid, model.dim, model.integrator.opts)
    if integrator.state() and not hasattr(integrator, "reset"):
        raise refuse(model.case, "physics.shifting",
                     f"integrator '{model.integrator.name}' carries data across steps and has no reset(), so its "
                     f"state would not follow the shifted particles; use one that carries nothing across steps")


def shifting_without_a_free_surface(model: Model, start: Start) -> None:
    """A shifting law that does not treat a free surface runs only where no fluid particle of the
    initial state lies at one (kernel sum below FREE_SURFACE_SUM, as the shifting pass finds it)."""
    law = model.shifting
    if law is None or law.plugin.free_surface(law.opts):
        return
    from ..loop.shifting import FREE_SURFACE_SUM

    P, shifter = start.particles, start.shifter
    shifter.displacement(P.x, P.v, P.rho, P.m, 0.0)
    low = int(np.count_nonzero(shifter.conc < FREE_SURFACE_SUM))
    if low:
        raise refuse(model.case, "physics.shifting",
                     f"'{law.name}' does not treat a free surface with these options (no removal of the shift's "
                     f"normal component there), and {low} fluid particles have a kernel sum below {FREE_SURFACE_SUM} "
                     f"(smallest {shifter.conc.min():.3f}): the scene has one; leave physics.shifting out or give the "
                     f"law an option that treats it (fickian: free_surface: true)")


def scene_gives_its_reference(model: Model, start: Start) -> None:
    """The scene's reference must exist for these options and this fluid (the standing wave's
    linear mode, for one: none when the wave is overdamped)."""
    case = model.case
    try:
        model.scene.reference(case.scene.opts, model.scene_context)
    except (ValueError, ArithmeticError) as exc:
        raise refuse(case, "scene", f"'{case.scene.name}' gives no reference for these options and fluid "
                                    f"({exc.__class__.__name__}: {exc})") from None


def scene_data_available(model: Model, start: Start) -> None:
    """The fixed data the diagnostics ask the scene for; a ValueError of the scene (e.g. no
    published table at this Reynolds number) refuses the case."""
    case = model.case
    for d in model.diagnostics:
        for name in getattr(d.plugin, "scene_data", ()):
            try:
                getattr(model.scene, name)(case.scene.opts, model.scene_context)
            except ValueError as exc:
                raise refuse(case, "output.diagnostics", f"'{d.name}' needs the scene's {name}: {exc}") from None


def sampled_points_inside_the_domain(model: Model, start: Start) -> None:
    """A diagnostic that samples the fluid at fixed points (``points(opts)``, a pressure probe)
    must sample inside the domain of a scene with walls: within the box its initial particles
    fill (their lattice cells), and not inside a wall, i.e. not inside a wall particle's lattice
    cell (every coordinate within dx/2 of its centre; a wall surface is the edge of the first
    layer's cells, so a point on the surface is accepted). Without walls the fluid may move
    anywhere, and nothing is refused."""
    samplers = [(i, d) for i, d in enumerate(model.diagnostics) if hasattr(d.plugin, "points")]
    if not samplers or not model.wall_sets:
        return
    walls = np.vstack([np.asarray(w.x, dtype=float) for w in start.scene.walls.values()])
    every = np.vstack([np.asarray(start.scene.x, dtype=float), walls])
    lo, hi = every.min(axis=0) - 0.5 * model.dx, every.max(axis=0) + 0.5 * model.dx
    for i, d in samplers:
        for point in np.asarray(d.plugin.points(d.opts), dtype=float):
            where, shown = f"output.diagnostics.{i}", tuple(float(c) for c in point)
            if np.any(point < lo) or np.any(point > hi):
                box = " x ".join(f"[{a:g}, {b:g}]" for a, b in zip(lo, hi))
                raise refuse(model.case, where, f"'{d.name}' samples {shown} m, outside the domain {box} m")
            nearest = float(np.abs(walls - point).max(axis=1).min())  # in the max norm: the cell
            if nearest < 0.5 * model.dx * (1.0 - 1e-9):
                raise refuse(model.case, where, f"'{d.name}' samples {shown} m, inside a wall (in the lattice cell of "
                                                f"a wall particle, {nearest / model.dx:.3g} dx from its centre along "
                                                f"each axis at most)")


def pushed_axes(forces, period: np.ndarray, x: np.ndarray) -> dict[int, float]:
    """The periodic axes along which the body forces ((plugin, parameters) pairs) have a net mean
    over the fluid positions ``x``, with that mean."""
    if not forces or not np.any(period > 0) or len(x) == 0:
        return {}
    g = np.zeros_like(x)
    for force, prm in forces:
        force.add(x, 0.0, prm, g)
    mean, scale = g.mean(axis=0), max(float(np.abs(g).max()), 1e-300)
    return {int(a): float(mean[a]) for a in np.flatnonzero(period > 0) if abs(mean[a]) > 1e-12 * scale}


def periodic_forces_are_resisted(model: Model, start: Start) -> None:
    """Without a wall whose viscous force resists it (a wall with a viscous mode, and a viscous
    operator), a body force with a mean along a periodic axis accelerates the fluid forever."""
    period = np.array(model.period)
    if not model.forces or not np.any(period > 0):
        return
    P, wall = start.particles, model.wall
    for axis, mean in pushed_axes(model.scheme().forces, period, P.x[P.fluid]).items():
        if wall is None or model.viscous is None or wall.plugin.viscous_velocity(wall.opts) is None:
            raise refuse(model.case, "physics.forces",
                         f"the body force has a mean {mean:.3g} m/s^2 along the periodic axis {'xyz'[axis]} and no "
                         f"wall's viscous force resists it: the fluid would accelerate forever")


def super_stepping_reaches(model: Model, start: Start) -> None:
    """An integrator that super-steps the viscous term can take the largest step of the case with
    its options (dt only falls below it as speeds and forces grow)."""
    plugin = model.integrator.plugin
    if getattr(plugin, "lifts_viscous_limit", False):
        why = plugin.cannot_step(model.integrator.opts, model.largest_step()[1], model.viscous_step())
        if why:
            raise refuse(model.case, "time.integrator", why)


def step_integrals_on_the_trajectory(model: Model, start: Start) -> None:
    """A diagnostic integrating the budget's rates over every step (``step_integrals``) samples
    each right-hand side as a point of the trajectory; a super-stepping integrator's viscous
    stages are not (RKL2's intermediate states only build its stability polynomial), so its
    integrals would be wrong by an amount nothing reports."""
    if getattr(model.integrator.plugin, "lifts_viscous_limit", False):
        for i, d in enumerate(model.diagnostics):
            if getattr(d.plugin, "step_integrals", False):
                raise refuse(model.case, f"output.diagnostics.{i}",
                             f"'{d.name}' integrates the energy budget's rates at every right-hand side, and "
                             f"'{model.integrator.name}' evaluates some off the trajectory (its super-stepped "
                             "viscous stages): use rk4 or kick_drift_kick for an energy budget")


CHECKS: list[Callable[[Model, Start], None]] = [
    kernel_fits_dimension, kernel_is_wide_enough, required_plugins, viscosity, diagnostics_hooks,
    diagnostics_accept_the_case,
    one_handler_per_role, walls_have_a_handler, periods_match_the_scene,
    memory, enough_particles, frames_not_too_close, bounded_steps, kernel_within_the_body,
    handlers_accept_the_domain, walls_thick_enough, periods_hold_the_kernel, forces_fit_the_scene,
    walls_slide_along_themselves, mirroring_walls_have_normals, shifting_integrator_resets,
    shifting_without_a_free_surface,
    scene_gives_its_reference, scene_data_available, sampled_points_inside_the_domain, periodic_forces_are_resisted,
    super_stepping_reaches, step_integrals_on_the_trajectory,
]


def check(model: Model) -> None:
    """Run every check on ``model``; the first that fails raises its CaseError."""
    start = Start(model)
    for each in CHECKS:
        each(model, start)
