"""From a validated case to the model a run executes: plugins, derived numbers, chosen terms.

The model names only the terms the case asks for: no body-force term without a force, no
viscous term for nu = 0. :func:`compose` ends with :func:`sphflow.model.checks.check`, so a composed
model is one that will run: every refusal of a case that cannot run sensibly is there, but for
the few without which no model exists (the scene refusing its options, a periodic handler its
period), raised here where the value is derived.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, make_dataclass
from functools import cache
from typing import ClassVar

from . import registry
from .checks import check
from .sizing import MAX_PARTICLES, VERLET_SKIN, ball_volume, h_over_dx, layers_for
from ..case.messages import refuse
from ..case.choices import PluginChoice
from ..case.schema import Case
from ..plugin import Domain, OperatorContext, SceneContext
from ..energy.rates import energy_partners
from ..loop.scheme import Chosen, SchemeBase, scheme_class, slot_fields, with_defaults
from .terms import TERMS, Term, slot_terms

CLASSIC_VISCOUS_NUMBER = 0.125  # dt <= 0.125 h^2 / nu (Morris et al. 1997), for integrators that declare none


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
class ModelBase:
    """A case made concrete: every plugin resolved once (below compose nothing looks one up by
    name), the derived sizes, and the terms the run will compute, each in the field of its slot
    (the term table's, added by :func:`model_class`: the case's choice, its default, or None
    for a term left out; the wall handler among the boundaries, for a scene with walls)."""

    case: Case
    scene: object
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
    term_table: ClassVar[tuple[Term, ...]]  # the term table its slots come from

    @property
    def mu(self) -> float:
        return self.case.fluid.rho0 * self.case.fluid.nu

    @property
    def wall_layers(self) -> int:
        """Layers of wall particles a wall needs: as many as the kernel support reaches."""
        return layers_for(self.kernel.plugin.support, self.h, self.dx)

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

    def scheme(self) -> SchemeBase:
        """The right-hand side's terms, with each force's parameters."""
        return scheme_class(self.term_table)(
            **{t.slot: getattr(self, t.slot) for t in slot_terms(self.term_table)}, period=self.period,
            wall_parameters=self.wall.plugin.parameters(self.wall.opts, self.domain) if self.wall else None,
            forces=tuple((f.plugin, f.plugin.parameters(f.opts, self.dim)) for f in self.forces))

    def dt_limits(self, vmax: float, gmax: float) -> dict[str, float]:
        t, f = self.case.time, self.case.fluid
        limits = {"acoustic": t.cfl * self.h / (f.c0 + vmax)}
        viscous = self.viscous_step()
        if viscous is not None and not getattr(self.integrator.plugin, "lifts_viscous_limit", False):
            limits["viscous"] = viscous
        if gmax > 0:
            limits["body force"] = t.force_number * math.sqrt(self.h / gmax)
        return limits

    def viscous_step(self) -> float | None:
        """viscous_number h^2 / nu (the case's number, else the integrator's), None without a
        viscous term: a limit of dt, or the forward-Euler step a super-stepping integrator is given."""
        t, f = self.case.time, self.case.fluid
        if self.viscous is None or f.nu <= 0:
            return None
        number = t.viscous_number or getattr(self.integrator.plugin, "viscous_number", CLASSIC_VISCOUS_NUMBER)
        return number * self.h**2 / f.nu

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
        return min(float(self.n_particles), ball_volume(self.dim) * radius**self.dim)

    def neighbour_list_bytes(self) -> float:
        """The int32 Verlet list, allocated 1.2 times the candidates (loop/neighbors.py)."""
        return 4.0 * 1.2 * self.n_particles * self.neighbours_per_particle()


@cache
def model_class(terms: tuple[Term, ...]) -> type[ModelBase]:
    """The model of a term table: :class:`ModelBase` with a keyword field per slot."""
    model = make_dataclass("Model", slot_fields(terms), bases=(ModelBase,), kw_only=True, namespace={"term_table": terms})
    model.__module__ = __name__
    return model


Model = model_class(TERMS)


def _scene_numbers(scene, case: Case, kernel: Chosen) -> tuple[int, float, int]:
    """(dim, dx, n_particles) from the scene plugin; its own failures become a CaseError. A scene
    that builds as many wall layers as the kernel needs (it has a ``wall_layers`` hook) counts
    with that number, ``wall_layers=``, the one its build gets as ``ctx.wall_layers``."""
    opts, res, name = case.scene.opts, case.discretization.resolution, case.scene.name
    try:
        dim = int(scene.dim(opts))
        dx = float(scene.spacing(opts, res))
    except Exception as exc:
        raise refuse(case, "scene", f"'{name}' refused these options ({exc.__class__.__name__}: {exc})") from None
    if not (math.isfinite(dx) and dx > 0):
        raise refuse(case, "scene", f"'{name}' with these options and discretization.resolution = {res} gives a "
                                     f"particle spacing dx = {dx:g}; its sizes must be positive and finite")
    if float(res) ** dim > MAX_PARTICLES:
        shape, most = {2: "square", 3: "cube"}.get(dim, "length"), int(MAX_PARTICLES ** (1 / dim))
        raise refuse(case, "discretization.resolution",
                      f"{res}^{dim} particles, a reference {shape} of them, exceed the 2^31 a run can index; "
                      f"at most {most}")
    layers = {}
    if hasattr(scene, "wall_layers"):
        layers["wall_layers"] = layers_for(kernel.plugin.support, h_over_dx(case, kernel.plugin, scene, dx) * dx, dx)
    try:
        n = int(scene.n_particles(opts, res, **layers))
    except Exception as exc:
        raise refuse(case, "scene", f"'{name}' cannot count its particles at discretization.resolution = {res} "
                                     f"({exc.__class__.__name__}: {exc})") from None
    return dim, dx, n


def _boundaries(case: Case, scene, dim: int) -> tuple[Chosen | None, tuple[float, ...], tuple[str, ...], list[Chosen]]:
    """(wall handler, period per axis, wall set names, every handler) from the case and the scene;
    the first handler of each role (checks.one_handler_per_role refuses a second)."""
    wall_sets = tuple(getattr(scene, "wall_sets", lambda o: ())(case.scene.opts))
    handlers = [(i, _chosen("boundary", b)) for i, b in enumerate(case.physics.boundaries)]
    walls = [b for _, b in handlers if b.plugin.role == "wall"]
    periodic = [(i, b) for i, b in handlers if b.plugin.role == "periodic"]
    period = (0.0,) * dim
    if periodic:
        i, b = periodic[0]
        try:
            period = tuple(float(p) for p in b.plugin.period(b.opts, dim))
        except ValueError as exc:
            raise refuse(case, f"physics.boundaries.{i}", str(exc)) from None
    return (walls[0] if walls else None), period, wall_sets, [b for _, b in handlers]


def _slots(case: Case, resolved: dict[str, Chosen | None]) -> dict[str, Chosen | None]:
    """Every slot of the case's term table: the plugin the case names, its default, or None (the
    viscous term only for nu > 0); those in ``resolved`` as given (the kernel, which sized the
    scene; the wall handler, which a list of boundaries holds)."""
    if case.fluid.nu <= 0:
        resolved = {**resolved, "viscous": None}  # whatever the case names
    named = {key: choice for key, _, choice in case.plugin_choices()}
    chosen = {t.slot: _chosen(t.kind, named[t.key]) if t.key in named else None
              for t in slot_terms(case.term_table) if t.slot not in resolved}
    return with_defaults({**chosen, **resolved}, case.term_table)


def compose(case: Case) -> Model:
    scene = registry.get("scene", case.scene.name)
    kernel = _chosen("kernel", case.discretization.kernel)
    dim, dx, n_particles = _scene_numbers(scene, case, kernel)
    wall, period, wall_sets, boundaries = _boundaries(case, scene, dim)
    model = model_class(case.term_table)(
        case=case,
        scene=scene,
        period=period,
        forces=[_chosen("force", f) for f in case.physics.forces],
        integrator=_chosen("integrator", case.time.integrator),
        diagnostics=[_chosen("diagnostic", d) for d in case.output.diagnostics],
        dim=dim,
        dx=dx,
        h=h_over_dx(case, kernel.plugin, scene, dx) * dx,
        n_particles=n_particles,
        wall_sets=wall_sets,
        boundaries=boundaries,
        **_slots(case, {"kernel": kernel, "wall": wall}),
    )
    if model.diffusion is not None and model.density_diffusion <= 0:
        model.diffusion = None  # delta = 0: the term is left out, not computed as zero
    check(model)
    return model
