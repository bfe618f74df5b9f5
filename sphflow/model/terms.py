"""The term table: every plugin group sphflow knows, one row each, and every list derived from it.

The registry's groups and contracts, the case's plugin choices (and so the schema's), the
composed model's terms, the scheme and the generated loop's imports are all read from ``TERMS``:
adding a slot is one row here, the case model's field that holds it (case/schema.py, checked against
this table when it is imported) and the loop code that calls it.

Light on purpose (no numba, no pydantic models of the case): the registry imports it.
"""
from __future__ import annotations

from dataclasses import dataclass, field

from ..plugin import (Boundary, Continuity, DensityDiffusion, Diagnostic, EquationOfState, Force, Integrator, Kernel,
                      PressureGradient, Scene, Shifting, ViscousOperator)


@dataclass(frozen=True)
class Term:
    """One plugin group.

    ``kind`` names it in the registry and in messages; ``group`` is its entry-point group;
    ``contract`` what a registered object must be (a sphflow.plugin description or protocol),
    ``as_class`` if it is registered as a class (sphflow instantiates it per run). ``key`` is
    where a case names it (a dotted path of the case model), ``many`` if that is a list.
    ``slot`` is the field of the model and the scheme that holds the resolved plugin (None for a group the
    right-hand side does not hold; for a list, the one the loop calls: the wall handler among
    the boundaries), and ``loop`` the functions the generated loop imports from it by target,
    {global name in the loop module: attribute of the plugin} (empty: not in the loop).
    A case that leaves out the continuity term gets its pressure gradient's energy partner
    (``PressureGradient.energy_partner``), so naming a pressure gradient alone keeps the budget
    closed; ``default`` only for a pressure gradient that has none.
    """

    kind: str
    group: str
    contract: type
    key: str
    slot: str | None = None
    many: bool = False
    as_class: bool = False
    loop: dict[str, str] = field(default_factory=dict)
    default: str = ""  # the plugin a case that names none gets ("": none, or what compose derives)


TERMS = (
    Term("kernel", "sphflow.kernels", Kernel, "discretization.kernel", slot="kernel",
         loop={"kernel_w": "w", "kernel_dwq": "dwq", "kernel_d2w": "d2w"}),
    Term("viscous", "sphflow.viscous", ViscousOperator, "physics.viscous", slot="viscous",
         loop={"viscous_pair": "pair"}),
    Term("eos", "sphflow.equations_of_state", EquationOfState, "physics.equation_of_state", slot="eos",
         loop={"eos_pressure": "pressure", "eos_density": "density", "eos_internal_energy": "internal_energy"}),
    Term("pressure_gradient", "sphflow.pressure_gradient", PressureGradient, "physics.pressure_gradient",
         slot="pressure_gradient", loop={"pressure_pair": "pair"}, default="sum"),
    Term("continuity", "sphflow.continuity", Continuity, "physics.continuity", slot="continuity",
         loop={"continuity_pair": "pair", "continuity_rate": "rate"}, default="volume"),
    Term("density_diffusion", "sphflow.density_diffusion", DensityDiffusion, "physics.density_diffusion",
         slot="diffusion", loop={"diffusion_pair": "pair"}),
    Term("shifting", "sphflow.shifting", Shifting, "physics.shifting", slot="shifting",
         loop={"shifting_pair": "pair", "shifting_coefficient": "coefficient"}),
    Term("boundary", "sphflow.boundaries", Boundary, "physics.boundaries", slot="wall", many=True,
         loop={"wall_pressure": "wall_pressure"}),
    Term("force", "sphflow.forces", Force, "physics.forces", many=True),
    Term("integrator", "sphflow.integrators", Integrator, "time.integrator", as_class=True),
    Term("scene", "sphflow.scenes", Scene, "scene"),
    Term("diagnostic", "sphflow.diagnostics", Diagnostic, "output.diagnostics", many=True),
)
BY_KIND = {t.kind: t for t in TERMS}



def loop_slots() -> list[Term]:
    """The terms the generated loop imports by target, in the order its imports are written."""
    return [t for t in TERMS if t.loop]
