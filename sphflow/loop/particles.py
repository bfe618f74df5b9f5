"""Particle state as a structure of arrays: positions, velocities, density, mass and identity.

A run holds named particle sets (``fluid``, and walls such as ``wall`` or ``lid``) in one set of
flat arrays, the fluid first: rows [0, n_fluid) are integrated in time, the rest are fixed wall
particles. The flat layout keeps the pair loop one loop over contiguous arrays; the fluid's
arrays are views of the leading rows.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class Particles:
    x: np.ndarray  # (N, dim) positions
    v: np.ndarray  # (N, dim) velocities (walls: their prescribed velocity)
    rho: np.ndarray  # (N,) densities (walls: set from the fluid at every right-hand side)
    m: np.ndarray  # (N,) masses, constant in time
    pid: np.ndarray  # (N,) identity, so snapshots stay in creation order after reordering
    set_id: np.ndarray  # (N,) int8: index into set_names
    set_names: tuple[str, ...] = ("fluid",)
    set_kinds: tuple[str, ...] = ("fluid",)
    n_fluid: int = 0
    wall_normal: np.ndarray | None = None  # (N - n_fluid, dim) the wall rows' unit normals, if every set gives them

    @classmethod
    def from_arrays(cls, x, v, rho, m) -> "Particles":
        """A fluid-only state."""
        x = np.ascontiguousarray(x, dtype=np.float64)
        n = x.shape[0]
        return cls(
            x=x,
            v=np.ascontiguousarray(v, dtype=np.float64).reshape(n, x.shape[1]),
            rho=np.ascontiguousarray(rho, dtype=np.float64).reshape(n),
            m=np.ascontiguousarray(m, dtype=np.float64).reshape(n),
            pid=np.arange(n, dtype=np.int64),
            set_id=np.zeros(n, np.int8),
            n_fluid=n,
        )

    @classmethod
    def from_sets(cls, sets: dict) -> "Particles":
        """Named :class:`~sphflow.plugin.SetState` s, ``fluid`` first, the walls after it."""
        names = ["fluid"] + [name for name in sets if name != "fluid"]
        parts = [sets[name] for name in names]
        dim = np.asarray(parts[0].x).shape[-1]

        def stack(attr, shape):
            return np.ascontiguousarray(np.concatenate(
                [np.asarray(getattr(s, attr), dtype=np.float64).reshape(len(s.m), *shape) for s in parts]))

        x, v = stack("x", (dim,)), stack("v", (dim,))
        n = x.shape[0]
        walls = parts[1:]
        normal = (np.ascontiguousarray(np.concatenate([np.asarray(s.normal, dtype=np.float64).reshape(len(s.m), dim)
                                                       for s in walls]))
                  if walls and all(s.normal is not None for s in walls) else None)
        return cls(
            x=x, v=v, rho=stack("rho", ()), m=stack("m", ()),
            pid=np.arange(n, dtype=np.int64),
            set_id=np.concatenate([np.full(len(s.m), k, np.int8) for k, s in enumerate(parts)]),
            set_names=tuple(names),
            set_kinds=tuple(s.kind for s in parts),
            n_fluid=len(parts[0].m),
            wall_normal=normal,
        )

    @property
    def n(self) -> int:
        return self.x.shape[0]

    @property
    def dim(self) -> int:
        return self.x.shape[1]

    @property
    def fluid(self) -> slice:
        return slice(0, self.n_fluid)

    def permute(self, order: np.ndarray) -> np.ndarray:
        """Reorder the fluid rows as they appear in ``order`` (a permutation of all rows, e.g.
        by cell, for memory locality of neighbours); the wall rows stay where they are. Returns
        the permutation of the fluid rows, for whatever else keeps one row per fluid particle."""
        order = order[order < self.n_fluid] if self.n_fluid < self.n else order
        for name in ("x", "v", "rho", "m", "pid"):
            array = getattr(self, name)
            array[: self.n_fluid] = array[order]
        return order

    def in_creation_order(self) -> np.ndarray:
        return np.argsort(self.pid, kind="stable")
