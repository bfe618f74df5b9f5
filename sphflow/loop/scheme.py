"""The terms of a right-hand side as resolved plugins: what compose hands down to the loop.

Light on purpose (no numba): ``sphflow validate`` composes a model without compiling anything.
"""
from __future__ import annotations

import importlib
from dataclasses import dataclass, field, make_dataclass
from functools import cache
from typing import Any, ClassVar

from . import codegen
from ..model import registry
from ..model.terms import BY_KIND, TERMS, Term, loop_slots, slot_terms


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


def with_defaults(chosen: dict[str, Chosen | None], terms: tuple[Term, ...]) -> dict[str, Chosen | None]:
    """``chosen`` (slot: plugin or None) with every slot a case may leave null and that has a
    default given it, in the table's order (the continuity term after the pressure gradient it partners)."""
    filled = dict(chosen)
    for term in slot_terms(terms):
        if term.nullable and term.default and filled.get(term.slot) is None:
            filled[term.slot] = default_term(term.kind, filled.get("pressure_gradient"))
    return filled


def slot_fields(terms: tuple[Term, ...]) -> list[tuple]:
    """The dataclass fields (for ``make_dataclass``) of a table's slots: each a Chosen, None for a
    term left out; one a case always names (the kernel, the equation of state) has no default."""
    always_named = {t.slot for t in slot_terms(terms) if not (t.many or t.nullable)}
    return [(t.slot, Chosen | None) if t.slot in always_named else (t.slot, Chosen | None, None)
            for t in slot_terms(terms)]


@dataclass(frozen=True)
class SchemeBase:
    """The terms of a right-hand side, each a resolved plugin in the field of its slot (the term
    table's, added by :func:`scheme_class`), None for a term left out; a slot with a default
    (the pressure gradient, the continuity term) given None gets its default here."""

    period: tuple[float, ...] = ()  # per axis, 0 for a non-periodic axis
    wall_parameters: Any = None  # the wall handler's parameters(opts, domain), computed by compose
    forces: tuple = field(default_factory=tuple)  # (Force, prm) pairs
    term_table: ClassVar[tuple[Term, ...]]  # the term table its slots come from

    def __post_init__(self):
        chosen = {t.slot: getattr(self, t.slot) for t in slot_terms(self.term_table)}
        for slot, plugin in with_defaults(chosen, self.term_table).items():
            object.__setattr__(self, slot, plugin)

    def loop_spec(self, dim: int) -> codegen.LoopSpec:
        op, dd, wall = self.viscous, self.diffusion, self.wall
        chosen = ((t.slot, getattr(self, t.slot)) for t in loop_slots(self.term_table))
        return codegen.LoopSpec(
            dim=dim,
            support=self.kernel.plugin.support,
            targets=tuple((slot, c.target) for slot, c in chosen if c is not None),
            uses_d2w=bool(op and op.plugin.uses_d2w),
            zero_beta=bool(op and op.plugin.zero_beta),
            diffusion_gradient=bool(dd and dd.plugin.needs_gradient),
            wall_viscosity=wall.plugin.viscous_velocity(wall.opts) if wall else None,
            period=tuple(self.period) if any(p > 0 for p in self.period) else (),
            shifting_surface=bool(self.shifting and self.shifting.plugin.free_surface(self.shifting.opts)),
        )


@cache
def scheme_class(terms: tuple[Term, ...]) -> type[SchemeBase]:
    """The scheme of a term table: :class:`SchemeBase` with a keyword field per slot."""
    scheme = make_dataclass("Scheme", slot_fields(terms), bases=(SchemeBase,), frozen=True, kw_only=True,
                            namespace={"term_table": terms})
    scheme.__module__ = __name__
    return scheme


Scheme = scheme_class(TERMS)
