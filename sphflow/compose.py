"""From a validated case to the model a run executes: plugins, derived numbers, chosen terms.

Cheap (no particles are built), so ``sphflow validate`` can print it. The model names only the
terms the case asks for: no body-force term without a force, no viscous term for nu = 0.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from . import registry
from .config import Case, CaseError
from .plugin import OperatorContext, SceneContext

def _bytes_per_particle(dim: int, stages: int) -> int:
    """State, pair-loop buffers and cell coordinates, integrator stages (all 8-byte words)."""
    state = (2 * dim + 3) * 8
    buffers = (3 * dim + 2) * 8 + (dim + 2) * 8
    integrator = (stages + 1) * (2 * dim + 1) * 8
    return state + buffers + integrator


@dataclass
class Model:
    case: Case
    scene: object
    kernel: object
    viscous: object | None
    forces: list
    integrator: type
    diagnostics: list
    dim: int
    dx: float
    h: float
    n_particles: int

    @property
    def mu(self) -> float:
        return self.case.fluid.rho0 * self.case.fluid.nu

    @property
    def scene_context(self) -> SceneContext:
        f = self.case.fluid
        return SceneContext(resolution=self.case.discretization.resolution, rho0=f.rho0, nu=f.nu, c0=f.c0)

    @property
    def operator_context(self) -> OperatorContext:
        f = self.case.fluid
        return OperatorContext(dim=self.dim, h=self.h, mu=self.mu, rho0=f.rho0, c0=f.c0)

    @property
    def density_diffusion(self) -> float:
        """delta h c0 of the delta-SPH term, 0 when the case leaves it out."""
        dd = self.case.physics.density_diffusion
        return dd.delta * self.h * self.case.fluid.c0 if dd.kind != "none" and dd.delta > 0 else 0.0

    def dt_limits(self, vmax: float, gmax: float) -> dict[str, float]:
        t, f = self.case.time, self.case.fluid
        limits = {"acoustic": t.cfl * self.h / (f.c0 + vmax)}
        if self.viscous is not None and f.nu > 0:
            limits["viscous"] = t.viscous_number * self.h**2 / f.nu
        if gmax > 0:
            limits["body force"] = t.force_number * math.sqrt(self.h / gmax)
        return limits

    def terms(self) -> list[tuple[str, bool, str]]:
        """(term, runs, why) for every term the scheme knows."""
        c = self.case
        visc = c.physics.viscous
        dd = c.physics.density_diffusion
        return [
            ("continuity", True, "always"),
            ("pressure gradient", True, f"linear EOS p = c0^2 (rho - rho0), c0 = {c.fluid.c0:g}"),
            ("viscous", self.viscous is not None,
             f"{visc.name}" if self.viscous is not None else ("physics.viscous is null" if visc is None else "nu = 0")),
            ("density diffusion", self.density_diffusion > 0,
             f"{dd.kind}, delta = {dd.delta:g}" if self.density_diffusion > 0 else "physics.density_diffusion.kind = none"),
            ("body force", bool(self.forces),
             ", ".join(f.name for f in c.physics.forces) if self.forces else "no physics.forces"),
            ("walls", False, "the scene has only a free surface"),
        ]

    def memory_estimate(self) -> int:
        """Bytes of particle arrays a run holds (neighbour cells excluded: O(cells), small)."""
        return self.n_particles * _bytes_per_particle(self.dim, self.integrator.stages)


def _check_required_forces(scene, case: Case) -> None:
    """A scene built in equilibrium with a body force runs only with that same force."""
    required = getattr(scene, "required_forces", lambda opts: {})(case.scene.opts)
    named = {f.name: f.opts.model_dump() for f in case.physics.forces}
    for name, options in required.items():
        if named.get(name) is None or any(named[name].get(k) != v for k, v in options.items()):
            want = ", ".join([f"name: {name}"] + [f"{k}: {v!r}" for k, v in options.items()])
            raise CaseError(f"physics.forces: scene '{case.scene.name}' is in equilibrium with the body force "
                            f"{{{want}}}; add it to physics.forces (found {named or 'none'})")


def compose(case: Case) -> Model:
    scene = registry.get("scene", case.scene.name)
    kernel = registry.get("kernel", case.discretization.kernel.name)
    dim = scene.dim(case.scene.opts)
    if dim not in kernel.dims:
        raise CaseError(f"discretization.kernel: '{kernel.name}' supports dims {kernel.dims}, the scene is {dim}D")
    h_over_dx = case.discretization.h_over_dx or kernel.default_h_over_dx
    if h_over_dx < kernel.min_h_over_dx:
        raise CaseError(
            f"discretization.h_over_dx = {h_over_dx:g} is too small for '{kernel.name}' "
            f"(support {kernel.support:g}h): use at least {kernel.min_h_over_dx:.3g}"
        )
    _check_required_forces(scene, case)
    dx = scene.spacing(case.scene.opts, case.discretization.resolution)
    diagnostics = [registry.get("diagnostic", d.name) for d in case.output.diagnostics]
    for d in diagnostics:
        if getattr(d, "needs_reference", False) and not hasattr(scene, "reference_at"):
            raise CaseError(f"output.diagnostics: '{d.name}' compares with an exact solution over time, "
                            f"which scene '{case.scene.name}' does not provide")
    viscous = None
    if case.physics.viscous is not None and case.fluid.nu > 0:
        viscous = registry.get("viscous", case.physics.viscous.name)
    return Model(
        case=case,
        scene=scene,
        kernel=kernel,
        viscous=viscous,
        forces=[registry.get("force", f.name) for f in case.physics.forces],
        integrator=registry.get("integrator", case.time.integrator.name),
        diagnostics=diagnostics,
        dim=dim,
        dx=dx,
        h=h_over_dx * dx,
        n_particles=scene.n_particles(case.scene.opts, case.discretization.resolution),
    )
