"""From a validated case to the model a run executes: plugins, derived numbers, chosen terms.

Cheap (no particles are built), so ``sphflow validate`` can print it. The model names only the
terms the case asks for: no body-force term without a force, no viscous term for nu = 0.

It also refuses, as bad input, a case that cannot run sensibly: a kernel that does not fit the
scene's dimension, is too narrow for the lattice or reaches past the whole body, an inviscid case
in a scene that needs a viscosity, a missing equilibrium force, a scene spacing
that is not positive, too few particles for any of them to half-fill a kernel support, more
memory than the machine has, and more than MAX_STEPS time steps to t_end.
"""
from __future__ import annotations

import math
import os
from dataclasses import dataclass, field

import numpy as np

from . import registry
from .config import Case, CaseError, PluginChoice
from .plugin import Domain, OperatorContext, SceneContext, energy_partners
from .scheme import Chosen, Scheme, default_term
from .terms import loop_slots

# At most this many time steps to t_end. With dt >= t_end / 1e9 at the start, the health check
# of a collapsing step (dt < 1e-6 dt0, health.py) fires while dt >= 1e-15 t_end, i.e. while
# t + dt still exceeds t in float64 (its spacing near t_end is 2.2e-16 t_end): the clock
# always advances, so a run cannot spin in place. 1e9 steps are also more than any run on
# one machine finishes (at 10 us a step, three hours even for a handful of particles).
MAX_STEPS = 10**9
# Frames may be closer than a time step (each step is then shortened to land on them), but not
# by more than this factor: shortened steps below 1e-6 dt0 would read as a collapsing step.
MIN_EVERY_OVER_DT = 1e-5
MAX_PARTICLES = 2**31 - 1  # the neighbour list indexes particles with int32
# A particle on a flat free surface has half its kernel support filled (kernel sum 0.5). A body
# in which no particle can do even that, however its particles are arranged, has no interior
# for SPH sums to approximate: its resolution is refused.
MIN_KERNEL_SUM = 0.5
VERLET_SKIN = 0.1  # = neighbors.SKIN (not imported here: it loads numba)
CLASSIC_VISCOUS_NUMBER = 0.125  # dt <= 0.125 h^2 / nu (Morris et al. 1997), for integrators that declare none


def _ball_volume(dim: int) -> float:
    return math.pi ** (dim / 2) / math.gamma(dim / 2 + 1)


def best_kernel_sum(kernel, dim: int, h_over_dx: float, n: int) -> float:
    """The largest kernel sum sum_j W_ij dx^dim (the Shepard sum, 1 for a filled support) that
    any particle can have among ``n`` particles on a lattice of spacing dx: the sum over the n
    lattice points nearest to it (the kernels are radially non-increasing)."""
    if n <= 0:
        return 0.0
    radius = kernel.support * h_over_dx  # in units of dx
    if n >= _ball_volume(dim) * (radius + 1.0) ** dim:
        return 1.0  # the n nearest points fill the whole support
    reach = min(radius, (n / _ball_volume(dim)) ** (1.0 / dim) + 2.0)
    m = int(math.floor(reach))
    axis = np.arange(-m, m + 1)
    grids = np.meshgrid(*([axis] * dim), indexing="ij")
    r2 = sum(g.astype(np.int64) ** 2 for g in grids).ravel()
    shells, counts = np.unique(r2, return_counts=True)  # sorted by distance
    w = getattr(kernel.w, "py_func", kernel.w)  # the plain function: no compilation for a check
    weights = np.array([w(math.sqrt(float(q2)) / h_over_dx, dim) for q2 in shells]) / h_over_dx**dim
    taken = np.minimum(counts, np.maximum(n - (np.cumsum(counts) - counts), 0))
    return float(np.sum(taken * weights))


def _physical_memory() -> int | None:
    try:
        return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (ValueError, OSError, AttributeError):
        return None


def _bytes_per_particle(dim: int, stages: int) -> int:
    """State, pair-loop buffers and cell coordinates, integrator stages (all 8-byte words)."""
    state = (2 * dim + 3) * 8
    buffers = (3 * dim + 2) * 8 + (dim + 2) * 8
    integrator = (stages + 1) * (2 * dim + 1) * 8
    return state + buffers + integrator


def _chosen(kind: str, choice: PluginChoice) -> Chosen:
    """The plugin a case names, resolved once, with the options load_case validated."""
    return Chosen(choice.name, registry.get(kind, choice.name), registry.info(kind, choice.name).target, choice.opts)


@dataclass
class Model:
    """A case made concrete: every plugin resolved once (below compose nothing looks one up by
    name), the derived sizes, and the terms the run will compute."""

    case: Case
    scene: object
    kernel: Chosen
    eos: Chosen
    viscous: Chosen | None
    diffusion: Chosen | None
    wall: Chosen | None  # the wall handler, for a scene with walls
    period: tuple[float, ...]  # per axis, 0 for a non-periodic axis
    forces: list[Chosen]
    integrator: Chosen
    diagnostics: list[Chosen]
    dim: int
    dx: float
    h: float
    n_particles: int
    wall_sets: tuple[str, ...] = ()
    boundaries: list[Chosen] = field(default_factory=list)  # every handler the case names
    shifting: Chosen | None = None  # particle shifting between steps, None for none
    pressure_gradient: Chosen | None = None  # the case's, or the default (compose fills it)
    continuity: Chosen | None = None  # the case's, or the pressure gradient's energy partner

    @property
    def mu(self) -> float:
        return self.case.fluid.rho0 * self.case.fluid.nu

    @property
    def wall_layers(self) -> int:
        """Layers of wall particles a wall needs: as many as the kernel support reaches."""
        return math.ceil(self.kernel.plugin.support * self.h / self.dx - 1e-9)

    @property
    def scene_context(self) -> SceneContext:
        f = self.case.fluid
        return SceneContext(resolution=self.case.discretization.resolution, rho0=f.rho0, nu=f.nu, c0=f.c0,
                            wall_layers=self.wall_layers)

    @property
    def operator_context(self) -> OperatorContext:
        f = self.case.fluid
        return OperatorContext(dim=self.dim, h=self.h, mu=self.mu, rho0=f.rho0, c0=f.c0)

    @property
    def domain(self) -> Domain:
        return Domain(dim=self.dim, dx=self.dx, h=self.h, support=self.kernel.plugin.support,
                      wall_sets=self.wall_sets)

    @property
    def density_diffusion(self) -> float:
        """The coefficient of the delta-SPH term (e.g. delta h c0), 0 when the case leaves it out."""
        dd = self.diffusion
        return float(dd.plugin.coefficient(self.operator_context, dd.opts)) if dd else 0.0

    def scheme(self) -> Scheme:
        """The right-hand side's terms, with each force's parameters."""
        return Scheme(**{t.slot: getattr(self, t.slot) for t in loop_slots()}, period=self.period,
                      wall_parameters=self.wall.plugin.parameters(self.wall.opts, self.domain) if self.wall else None,
                      forces=tuple((f.plugin, f.plugin.parameters(f.opts, self.dim)) for f in self.forces))

    def dt_limits(self, vmax: float, gmax: float) -> dict[str, float]:
        t, f = self.case.time, self.case.fluid
        limits = {"acoustic": t.cfl * self.h / (f.c0 + vmax)}
        if self.viscous is not None and f.nu > 0:
            number = t.viscous_number or getattr(self.integrator.plugin, "viscous_number", CLASSIC_VISCOUS_NUMBER)
            limits["viscous"] = number * self.h**2 / f.nu
        if gmax > 0:
            limits["body force"] = t.force_number * math.sqrt(self.h / gmax)
        return limits

    def largest_step(self) -> tuple[str, float]:
        """The binding limit and the largest dt the run can take (speeds and forces only lower it)."""
        limits = self.dt_limits(0.0, 0.0)
        binding = min(limits, key=limits.get)
        return binding, limits[binding]

    def least_steps(self) -> float:
        """Steps to t_end at the largest dt the run can take, shortened to land on every frame."""
        return self.case.time.t_end / min(self.largest_step()[1], self.case.output.every)

    def terms(self) -> list[tuple[str, bool, str]]:
        """(term, runs, why) for every term the scheme knows."""
        c = self.case
        visc = c.physics.viscous
        periodic = [f"{'xyz'[k]}: {p:g}" for k, p in enumerate(self.period) if p > 0]
        return [
            ("continuity", True, self.continuity.name),
            ("pressure gradient", True, f"{self.pressure_gradient.name}, equation of state '{self.eos.name}', "
                                        f"c0 = {c.fluid.c0:g}" + self._partnership()),
            ("viscous", self.viscous is not None,
             f"{visc.name}" if self.viscous is not None else ("physics.viscous is null" if visc is None else "nu = 0")),
            ("density diffusion", self.diffusion is not None,
             f"{self.diffusion.name}, coefficient {self.density_diffusion:.4g}" if self.diffusion is not None
             else "physics.density_diffusion is none"),
            ("body force", bool(self.forces),
             ", ".join(f.name for f in self.forces) if self.forces else "no physics.forces"),
            ("walls", self.wall is not None,
             f"{self.wall.name} on {', '.join(self.wall_sets)}" if self.wall else "the scene has no wall particles"),
            ("periodic", bool(periodic), ", ".join(periodic) if periodic else "no periodic axis"),
            ("particle shifting", self.shifting is not None,
             self.shifting.name if self.shifting is not None else "physics.shifting is none"),
        ]

    def _partnership(self) -> str:
        """What the energy budget can say of the pressure and continuity terms' exchange."""
        pg, cont = self.pressure_gradient, self.continuity
        if energy_partners(pg.plugin, cont.plugin):
            return ""
        partner = pg.plugin.energy_partner
        why = f"its partner is '{partner}'" if partner else "it has none"
        return (f"; not the energy partner of continuity '{cont.name}' ({why}): the budget's "
                f"rate_identity_residual holds the fluid pairs' exchange")

    def memory_estimate(self) -> int:
        """Bytes of particle arrays a run holds (neighbour cells excluded: O(cells), small)."""
        return self.n_particles * _bytes_per_particle(self.dim, self.integrator.plugin.stages)

    def neighbours_per_particle(self) -> float:
        """Lattice points within the Verlet radius (kernel radius plus skin): candidates a particle has."""
        radius = self.kernel.plugin.support * self.h * (1.0 + VERLET_SKIN) / self.dx
        return min(float(self.n_particles), _ball_volume(self.dim) * radius**self.dim)

    def neighbour_list_bytes(self) -> float:
        """The int32 Verlet list, allocated 1.2 times the candidates (neighbors.py)."""
        return 4.0 * 1.2 * self.n_particles * self.neighbours_per_particle()


def _refuse(case: Case, key: str, message: str) -> CaseError:
    """A CaseError located like the loader's: 'file:line: key 'a.b': message'."""
    return CaseError(f"{case.where(key)}key '{key}': {message}")


def _check_required_plugins(scene, case: Case) -> None:
    """A scene built in equilibrium with a body force runs only with that same force; one whose
    reference assumes a boundary handler's options (a no-slip bottom) only with those."""
    for hook, key, what in (("required_forces", "forces", "is in equilibrium with the body force"),
                            ("required_boundaries", "boundaries", "gives its reference for the boundary handler")):
        required = getattr(scene, hook, lambda opts: {})(case.scene.opts)
        named = {p.name: p.opts.model_dump() for p in getattr(case.physics, key)}
        for name, options in required.items():
            if named.get(name) is None or any(named[name].get(k) != v for k, v in options.items()):
                want = ", ".join([f"name: {name}"] + [f"{k}: {v!r}" for k, v in options.items()])
                raise _refuse(case, f"physics.{key}", f"scene '{case.scene.name}' {what} {{{want}}}; add it to "
                                                      f"physics.{key} (found {named or 'none'})")


def _check_viscosity(scene, case: Case) -> None:
    """An inviscid case (fluid.nu = 0) runs only in a scene that does not declare it needs a
    viscosity (``requires_viscosity``: why, e.g. a Reynolds number or an exact viscous solution)."""
    why = getattr(scene, "requires_viscosity", None)
    if case.fluid.nu == 0 and why:
        raise _refuse(case, "fluid.nu", f"0 (inviscid), but scene '{case.scene.name}' needs a viscosity: {why}; "
                                        f"give fluid.nu > 0")


def _scene_numbers(scene, case: Case) -> tuple[int, float, int]:
    """(dim, dx, n_particles) from the scene plugin; its own failures become a CaseError."""
    opts, res, name = case.scene.opts, case.discretization.resolution, case.scene.name
    try:
        dim = int(scene.dim(opts))
        dx = float(scene.spacing(opts, res))
    except Exception as exc:
        raise _refuse(case, "scene", f"'{name}' refused these options ({exc.__class__.__name__}: {exc})") from None
    if not (math.isfinite(dx) and dx > 0):
        raise _refuse(case, "scene", f"'{name}' with these options and discretization.resolution = {res} gives a "
                                     f"particle spacing dx = {dx:g}; its sizes must be positive and finite")
    if float(res) ** dim > MAX_PARTICLES:
        shape, most = {2: "square", 3: "cube"}.get(dim, "length"), int(MAX_PARTICLES ** (1 / dim))
        raise _refuse(case, "discretization.resolution",
                      f"{res}^{dim} particles, a reference {shape} of them, exceed the 2^31 a run can index; "
                      f"at most {most}")
    try:
        n = int(scene.n_particles(opts, res))
    except Exception as exc:
        raise _refuse(case, "scene", f"'{name}' cannot count its particles at discretization.resolution = {res} "
                                     f"({exc.__class__.__name__}: {exc})") from None
    return dim, dx, n


def _h_over_dx(scene, case: Case, kernel, dx: float) -> float:
    """The case's h/dx (the kernel's default if unset), grown by ``discretization.h_scaling``."""
    d = case.discretization
    h_over_dx = d.h_over_dx or kernel.default_h_over_dx
    if d.h_scaling is None:
        return h_over_dx
    dx_ref = float(scene.spacing(case.scene.opts, d.h_scaling.reference_resolution))
    return h_over_dx * (dx_ref / dx) ** (1.0 - d.h_scaling.exponent)


def _min_resolution(scene, case: Case, kernel, dim: int, h_over_dx: float) -> int | None:
    """The smallest resolution whose particles pass MIN_KERNEL_SUM (None beyond 1e5 particles or 1000)."""
    for res in range(1, 1001):
        n = int(scene.n_particles(case.scene.opts, res))
        if n > 100_000:
            return None
        if best_kernel_sum(kernel, dim, h_over_dx, n) >= MIN_KERNEL_SUM:
            return res
    return None


def _check_size(model: Model, h_over_dx: float) -> None:
    """Enough particles for the kernel, not more than the machine holds, a bounded number of steps."""
    case, kernel, n, res = model.case, model.kernel.plugin, model.n_particles, model.case.discretization.resolution
    memory, ram = model.memory_estimate() + model.neighbour_list_bytes(), _physical_memory()
    if ram is not None and memory > ram:
        raise _refuse(case, "discretization.resolution",
                      f"{res} gives {n} particles, which need about {memory / 2**30:.3g} GiB, more than this "
                      f"machine's {ram / 2**30:.3g} GiB")
    best = best_kernel_sum(kernel, model.dim, h_over_dx, n)
    if best < MIN_KERNEL_SUM:
        low = _min_resolution(model.scene, case, kernel, model.dim, h_over_dx)
        hint = f"use at least {low}" if low else "raise it or lower discretization.h_over_dx"
        raise _refuse(case, "discretization.resolution",
                      f"{res} gives {n} particle{'s' * (n != 1)}, too few for the {kernel.name} kernel at h/dx = "
                      f"{h_over_dx:.4g}: however they are placed, none fills half of its support (kernel sum at best "
                      f"{best:.2f}; a particle on a flat free surface has 0.5); {hint}")
    binding, dt = model.largest_step()
    t_end, every = case.time.t_end, case.output.every
    if every < MIN_EVERY_OVER_DT * dt:
        raise _refuse(case, "output.every", f"{every:g} s is shorter than {MIN_EVERY_OVER_DT:g} of a time step "
                                            f"(the {binding} limit, {dt:.3g} s); record less often")
    steps = model.least_steps()
    if steps > MAX_STEPS:
        why = f"the {binding} limit" if dt <= every else "output.every"
        raise _refuse(case, "time.t_end", f"{t_end:g} s needs at least {steps:.3g} steps of at most "
                                          f"{min(dt, every):.3g} s ({why}); at most {MAX_STEPS:.0e} steps are allowed")


def _check_extent(model: Model) -> None:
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
        raise _refuse(case, "discretization.h_over_dx",
                      f"the {model.kernel.name} kernel's support radius {model.kernel.plugin.support:g} h = "
                      f"{radius:.4g} m (h/dx = {model.h / model.dx:.4g}, dx = {model.dx:.4g} m) is larger than the "
                      f"body, {size:.4g} m along {'xyz'[axis]}: it reaches past both sides from every particle, so "
                      f"nothing inside is resolved; lower discretization.h_over_dx or raise "
                      f"discretization.resolution to at least {math.ceil(res * radius / size)}")


def _boundaries(case: Case, scene, dim: int) -> tuple[Chosen | None, tuple[float, ...], tuple[str, ...], list[Chosen]]:
    """(wall handler, period per axis, wall set names, every handler) from the case and the scene."""
    opts = case.scene.opts
    wall_sets = tuple(getattr(scene, "wall_sets", lambda o: ())(opts))
    handlers = [(i, _chosen("boundary", b)) for i, b in enumerate(case.physics.boundaries)]
    walls = [(i, b) for i, b in handlers if b.plugin.role == "wall"]
    periodic = [(i, b) for i, b in handlers if b.plugin.role == "periodic"]
    for role, chosen in (("wall", walls), ("periodic", periodic)):
        if len(chosen) > 1:
            raise _refuse(case, "physics.boundaries", f"{len(chosen)} {role} handlers "
                                                      f"({', '.join(b.name for _, b in chosen)}); name one")
    if wall_sets and not walls:
        installed = [n for n in registry.names("boundary") if registry.get("boundary", n).role == "wall"]
        raise _refuse(case, "physics.boundaries", f"scene '{case.scene.name}' has walls ({', '.join(wall_sets)}) and "
                                                  f"the case names no wall handler; add one of: "
                                                  f"{', '.join(installed) or 'none installed'}")
    period = (0.0,) * dim
    if periodic:
        i, b = periodic[0]
        try:
            period = tuple(float(p) for p in b.plugin.period(b.opts, dim))
        except ValueError as exc:
            raise _refuse(case, f"physics.boundaries.{i}", str(exc)) from None
    scene_period = tuple(getattr(scene, "period", lambda o: (0.0,) * dim)(opts))
    for axis, (want, have) in enumerate(zip(scene_period, period)):
        if not math.isclose(want, have, rel_tol=1e-12, abs_tol=0.0) and (want > 0 or have > 0):
            where = f"physics.boundaries.{periodic[0][0]}" if periodic else "physics.boundaries"
            raise _refuse(case, where, f"scene '{case.scene.name}' is periodic along {'xyz'[axis]} with period "
                                       f"{want:g} m, the case gives {have:g} m" if want > 0 else
                                       f"axis {'xyz'[axis]} is periodic in the case but not in scene '{case.scene.name}'")
    return (walls[0][1] if walls else None), period, wall_sets, [b for _, b in handlers]


def _check_boundaries(model: Model) -> None:
    """The handlers' own checks, the wall thickness and the periods against the kernel."""
    case = model.case
    for i, b in enumerate(model.boundaries):
        if b.plugin.check is not None:
            try:
                b.plugin.check(b.opts, model.domain)
            except ValueError as exc:
                raise _refuse(case, f"physics.boundaries.{i}", str(exc)) from None
    layers = getattr(model.scene, "wall_layers", lambda o: None)(case.scene.opts) if model.wall_sets else None
    if layers is not None and layers < model.wall_layers:
        raise _refuse(case, "scene", f"walls of {layers} particle layer{'s' * (layers != 1)} are thinner than the "
                                     f"kernel support ({model.kernel.plugin.support:g} h = {model.wall_layers} layers at "
                                     f"h/dx = {model.h / model.dx:.4g}): fluid next to them would miss neighbours; use "
                                     f"at least {model.wall_layers}")
    reach = 3.0 * model.kernel.plugin.support * model.h * (1.0 + VERLET_SKIN)
    for axis, p in enumerate(model.period):
        if 0 < p < reach:
            raise _refuse(case, "physics.boundaries", f"the period {p:g} m along {'xyz'[axis]} is shorter than three "
                                                      f"kernel supports with skin ({reach:.3g} m); raise "
                                                      f"discretization.resolution or the period")


def _check_intervals(case: Case) -> None:
    """Snapshots and checkpoints land on frames: their intervals are whole multiples of output.every."""
    every = case.output.every
    for key in ("snapshot_every", "checkpoint_every"):
        value = getattr(case.output, key)
        if value is not None and (value < every or abs(value / every - round(value / every)) > 1e-9 * value / every):
            raise _refuse(case, f"output.{key}", f"{value:g} s is not a whole multiple of output.every = {every:g} s")


def _pressure_and_continuity(case: Case) -> tuple[Chosen, Chosen]:
    """The case's pressure gradient and continuity term; for one it leaves out, the default
    (the continuity term's: the pressure gradient's energy partner)."""
    named = case.physics.pressure_gradient
    pg = _chosen("pressure_gradient", named) if named is not None else default_term("pressure_gradient")
    named = case.physics.continuity
    return pg, _chosen("continuity", named) if named is not None else default_term("continuity", pg)


def compose(case: Case) -> Model:
    scene = registry.get("scene", case.scene.name)
    kernel = _chosen("kernel", case.discretization.kernel)
    dim, dx, n_particles = _scene_numbers(scene, case)
    k = kernel.plugin
    if dim not in k.dims:
        raise _refuse(case, "discretization.kernel",
                      f"'{kernel.name}' supports dims {k.dims}, the scene is {dim}D")
    h_over_dx = _h_over_dx(scene, case, k, dx)
    if h_over_dx < k.min_h_over_dx:
        raise _refuse(case, "discretization.h_over_dx",
                      f"{h_over_dx:g} is too small for '{kernel.name}' (support {k.support:g}h): "
                      f"use at least {k.min_h_over_dx:.3g}")
    _check_required_plugins(scene, case)
    _check_viscosity(scene, case)
    diagnostics = [_chosen("diagnostic", d) for d in case.output.diagnostics]
    for d in diagnostics:
        hooks = ["reference_at"] * bool(getattr(d.plugin, "needs_reference", False))
        for hook in hooks + list(getattr(d.plugin, "scene_fields", ())) + list(getattr(d.plugin, "scene_data", ())):
            if not hasattr(scene, hook):
                raise _refuse(case, "output.diagnostics", f"'{d.name}' needs the scene's {hook}, which scene "
                                                          f"'{case.scene.name}' does not provide")
    viscous = None
    if case.physics.viscous is not None and case.fluid.nu > 0:
        viscous = _chosen("viscous", case.physics.viscous)
    dd = case.physics.density_diffusion
    diffusion = _chosen("density_diffusion", dd) if dd is not None else None
    wall, period, wall_sets, boundaries = _boundaries(case, scene, dim)
    pressure_gradient, continuity = _pressure_and_continuity(case)
    model = Model(
        case=case,
        scene=scene,
        kernel=kernel,
        eos=_chosen("eos", case.physics.equation_of_state),
        viscous=viscous,
        diffusion=diffusion,
        wall=wall,
        period=period,
        forces=[_chosen("force", f) for f in case.physics.forces],
        integrator=_chosen("integrator", case.time.integrator),
        diagnostics=diagnostics,
        dim=dim,
        dx=dx,
        h=h_over_dx * dx,
        n_particles=n_particles,
        wall_sets=wall_sets,
        boundaries=boundaries,
        shifting=_chosen("shifting", case.physics.shifting) if case.physics.shifting is not None else None,
        pressure_gradient=pressure_gradient,
        continuity=continuity,
    )
    if diffusion is not None and model.density_diffusion <= 0:
        model.diffusion = None  # delta = 0: the term is left out, not computed as zero
    _check_size(model, h_over_dx)
    _check_extent(model)
    _check_boundaries(model)
    _check_intervals(case)
    return model
