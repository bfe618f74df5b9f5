"""Particle state as a structure of arrays: positions, velocities, density, mass and identity."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class Particles:
    x: np.ndarray  # (N, dim) positions
    v: np.ndarray  # (N, dim) velocities
    rho: np.ndarray  # (N,) densities
    m: np.ndarray  # (N,) masses, constant in time
    pid: np.ndarray  # (N,) identity, so snapshots stay in creation order after reordering

    @classmethod
    def from_arrays(cls, x, v, rho, m) -> "Particles":
        x = np.ascontiguousarray(x, dtype=np.float64)
        n = x.shape[0]
        return cls(
            x=x,
            v=np.ascontiguousarray(v, dtype=np.float64).reshape(n, x.shape[1]),
            rho=np.ascontiguousarray(rho, dtype=np.float64).reshape(n),
            m=np.ascontiguousarray(m, dtype=np.float64).reshape(n),
            pid=np.arange(n, dtype=np.int64),
        )

    @property
    def n(self) -> int:
        return self.x.shape[0]

    @property
    def dim(self) -> int:
        return self.x.shape[1]

    def permute(self, order: np.ndarray) -> None:
        """Reorder every array alike (by cell, for memory locality of neighbours)."""
        for name in ("x", "v", "rho", "m", "pid"):
            setattr(self, name, np.ascontiguousarray(getattr(self, name)[order]))

    def in_creation_order(self) -> np.ndarray:
        return np.argsort(self.pid, kind="stable")
