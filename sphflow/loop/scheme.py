"""The terms of a right-hand side as resolved plugins: what compose hands down to the loop.

Light on purpose (no numba): ``sphflow validate`` composes a model without compiling anything.
"""
from __future__ import annotations

import importlib
from dataclasses import dataclass, field
from typing import Any

from . import codegen
from ..model import registry
from ..model.terms import BY_KIND, loop_slots


@dataclass(frozen=True)
class Chosen:
    """A plugin resolved once: the object, the target generated code imports, its options."""

    name: str
    plugin: Any
    target: str  # "module:attribute"
    opts: Any


def choose(kind: str, ref: str, opts=None) -> Chosen:
    """A registered name, or a "module:attribute" target (a plugin under test that no
    distribution registers yet), with its options (the plugin's defaults if None)."""
    if ":" in ref:
        module, attr = ref.split(":", 1)
        plugin, target = getattr(importlib.import_module(module), attr), ref
    else:
        plugin, target = registry.get(kind, ref), registry.info(kind, ref).target
    model = getattr(plugin, "options", None)
    if opts is None:
        opts = model() if model else None
    elif isinstance(opts, dict) and model is not None:  # plain options, as a case file gives them
        opts = model.model_validate(opts)
    return Chosen(getattr(plugin, "name", ref), plugin, target, opts)


def default_term(kind: str, pressure_gradient: Chosen | None = None) -> Chosen:
    """The built-in a case that names none gets (sphflow.model.terms): for the continuity term the
    pressure gradient's energy partner, else (or if it has none) the table's default."""
    partner = pressure_gradient.plugin.energy_partner if kind == "continuity" else ""
    return choose(kind, partner or BY_KIND[kind].default)


@dataclass(frozen=True)
class Scheme:
    """The terms of a right-hand side, each a resolved plugin; None for a term left out (the
    pressure gradient and the continuity term: None for the default, filled in here)."""

    kernel: Chosen
    eos: Chosen
    viscous: Chosen | None = None
    diffusion: Chosen | None = None
    wall: Chosen | None = None
    shifting: Chosen | None = None  # its pass is compiled into the same module, run between steps
    period: tuple[float, ...] = ()  # per axis, 0 for a non-periodic axis
    wall_parameters: Any = None  # the wall handler's parameters(opts, domain), computed by compose
    forces: tuple = field(default_factory=tuple)  # (Force, prm) pairs
    pressure_gradient: Chosen | None = None
    continuity: Chosen | None = None

    def __post_init__(self):
        if self.pressure_gradient is None:
            object.__setattr__(self, "pressure_gradient", default_term("pressure_gradient"))
        if self.continuity is None:
            object.__setattr__(self, "continuity", default_term("continuity", self.pressure_gradient))

    def loop_spec(self, dim: int) -> codegen.LoopSpec:
        op, dd, wall = self.viscous, self.diffusion, self.wall
        chosen = ((t.slot, getattr(self, t.slot)) for t in loop_slots())
        return codegen.LoopSpec(
            dim=dim,
            support=self.kernel.plugin.support,
            targets=tuple((slot, c.target) for slot, c in chosen if c is not None),
            uses_d2w=bool(op and op.plugin.uses_d2w),
            diffusion_gradient=bool(dd and dd.plugin.needs_gradient),
            no_slip=bool(wall and wall.plugin.no_slip(wall.opts)),
            period=tuple(self.period) if any(p > 0 for p in self.period) else (),
            shifting_surface=bool(self.shifting and self.shifting.plugin.free_surface(self.shifting.opts)),
        )
