"""Cell-linked list: particles binned in cells of side = kernel support, by a counting sort.

O(N) per build. The pair loop visits the 3**dim cells around a particle's own cell, so every
neighbour within the support is found. ``order`` lists particles cell by cell; the simulation
permutes its state by it now and then so that neighbours sit close in memory.
"""
from __future__ import annotations

import numpy as np
from numba import njit


class NonFinitePositions(RuntimeError):
    """A position is NaN or infinite: a blown-up run, which the simulation reports as diverged."""


@njit(cache=True)
def _bin(x, origin, inv_cell, shape, coord, counts, order):
    n, dim = x.shape
    ncell = counts.shape[0] - 1
    cid = np.empty(n, np.int64)
    counts[:] = 0
    for i in range(n):
        c = 0
        for k in range(dim):
            ck = int((x[i, k] - origin[k]) * inv_cell)
            ck = min(max(ck, 0), shape[k] - 1)
            coord[i, k] = ck
            c = c * shape[k] + ck
        cid[i] = c
        counts[c + 1] += 1
    for c in range(ncell):
        counts[c + 1] += counts[c]
    fill = counts[:ncell].copy()
    for i in range(n):
        order[fill[cid[i]]] = i
        fill[cid[i]] += 1


class CellList:
    """Reusable binning of one set of particles; arrays grow, never shrink, between builds."""

    def __init__(self, n: int, dim: int, cell_size: float, max_cells_per_particle: int = 8):
        self.dim = dim
        self.cell_size = cell_size
        self.max_cells = max_cells_per_particle * max(n, 1) + 4**dim
        self.coord = np.zeros((n, dim), np.int64)
        self.order = np.arange(n, dtype=np.int64)
        self.start = np.zeros(2, np.int64)
        self.shape = np.ones(dim, np.int64)

    def build(self, x: np.ndarray) -> None:
        n = x.shape[0]
        if n == 0:
            self.start = np.zeros(2, np.int64)
            return
        lo = x.min(axis=0)
        hi = x.max(axis=0)
        if not (np.isfinite(lo).all() and np.isfinite(hi).all()):
            raise NonFinitePositions("particle positions are not finite")
        cell = self.cell_size
        shape = np.floor((hi - lo) / cell).astype(np.int64) + 1
        while np.prod(shape.astype(float)) > self.max_cells:
            # sparse or spread-out particles: coarser cells stay correct (a 3**dim block still
            # covers the support) and keep the memory O(N)
            cell *= 2.0
            shape = np.floor((hi - lo) / cell).astype(np.int64) + 1
        ncell = int(np.prod(shape))
        if self.start.shape[0] < ncell + 1:
            self.start = np.zeros(2 * ncell + 1, np.int64)
        self.shape = shape
        _bin(x, lo, 1.0 / cell, shape, self.coord, self.start[: ncell + 1], self.order)
