"""Neighbour search: a cell-linked list (counting sort, O(N)) feeding a Verlet neighbour list.

The pair loop walks a compressed list of candidate neighbours (``offsets``, ``nbr``) gathered
within ``radius + skin``. Every call of :meth:`NeighbourList.update` checks how far particles
moved since the list was built; while no particle moved more than skin/2, every pair closer
than ``radius`` is still in the list, so the list serves many right-hand sides (all four RK4
stages and several steps) and is rebuilt only when needed. The loop itself keeps the exact
cut-off test.
"""
from __future__ import annotations

import numpy as np
from numba import njit, prange

SKIN = 0.1  # skin of the Verlet list, as a fraction of the kernel radius


class NonFinitePositions(RuntimeError):
    """A position is NaN or infinite: a blown-up run, which the simulation reports as diverged."""


@njit(cache=True)
def _bin(x, origin, inv_cell, period, shape, coord, counts, order):
    """Counting sort of particles into cells; on a periodic axis (period > 0) the position is
    taken modulo the period first, so a particle just across the seam lands in its cell."""
    n, dim = x.shape
    ncell = counts.shape[0] - 1
    cid = np.empty(n, np.int64)
    counts[:] = 0
    for i in range(n):
        c = 0
        for k in range(dim):
            if period[k] > 0.0:
                ck = int((x[i, k] - period[k] * np.floor(x[i, k] / period[k])) * inv_cell[k])
            else:
                ck = int((x[i, k] - origin[k]) * inv_cell[k])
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
    """Binning of particles in cells of side >= ``cell_size``; ``order`` lists them cell by cell.

    A periodic axis (``period[k] > 0``) is cut into whole cells of the period, at least three, so
    the neighbour block of a cell never meets the same cell twice."""

    def __init__(self, n: int, dim: int, cell_size: float, max_cells_per_particle: int = 8, period=()):
        self.dim = dim
        self.cell_size = cell_size
        self.period = np.array(period if len(period) else (0.0,) * dim, dtype=np.float64)
        self.periodic = self.period > 0
        if np.any(self.period[self.periodic] < 3.0 * cell_size):
            raise ValueError(f"a period shorter than three neighbour cells ({3.0 * cell_size:g})")
        self.max_cells = max_cells_per_particle * max(n, 1) + 4**dim
        self.coord = np.zeros((n, dim), np.int64)
        self.order = np.arange(n, dtype=np.int64)
        self.start = np.zeros(2, np.int64)
        self.shape = np.ones(dim, np.int64)

    def build(self, x: np.ndarray) -> None:
        if x.shape[0] == 0:
            return
        lo = x.min(axis=0)
        hi = x.max(axis=0)
        if not (np.isfinite(lo).all() and np.isfinite(hi).all()):
            raise NonFinitePositions("particle positions are not finite")
        cell = self.cell_size
        shape = self._shape(lo, hi, cell)
        while np.prod(shape.astype(float)) > self.max_cells and not self.periodic.any():
            # sparse or spread-out particles: coarser cells stay correct (a 3**dim block still
            # covers the radius) and keep the memory O(N)
            cell *= 2.0
            shape = self._shape(lo, hi, cell)
        inv_cell = np.full(self.dim, 1.0 / cell)
        inv_cell[self.periodic] = shape[self.periodic] / self.period[self.periodic]
        ncell = int(np.prod(shape))
        if self.start.shape[0] < ncell + 1:
            self.start = np.zeros(2 * ncell + 1, np.int64)
        self.shape = shape
        _bin(x, lo, inv_cell, self.period, shape, self.coord, self.start[: ncell + 1], self.order)

    def _shape(self, lo, hi, cell):
        shape = np.floor((hi - lo) / cell).astype(np.int64) + 1
        shape[self.periodic] = np.floor(self.period[self.periodic] / cell).astype(np.int64)
        return shape


@njit(parallel=True, cache=True)
def _max_displacement2(x, x_ref, period):
    """Largest squared displacement since the list was built (minimum image on periodic axes,
    so a particle wrapped across the seam counts as having moved only its step)."""
    worst = 0.0
    for i in prange(x.shape[0]):
        d2 = 0.0
        for k in range(x.shape[1]):
            d = x[i, k] - x_ref[i, k]
            if period[k] > 0.0:
                d -= period[k] * np.floor(d / period[k] + 0.5)
            d2 += d * d
        worst = max(worst, d2)
    return worst


class NeighbourList:
    """Candidate neighbours within ``radius * (1 + SKIN)`` in compressed rows, rebuilt on demand."""

    def __init__(self, n: int, dim: int, radius: float, loops, period=()):
        """``loops``: the generated module whose count/fill passes are specialised on dim and
        periodic axes; ``period``: per axis, 0 for a non-periodic one."""
        self.loops = loops
        self.radius = radius
        self.skin = SKIN * radius
        self.cells = CellList(n, dim, radius + self.skin, period=period)
        self.offsets = np.zeros(n + 1, np.int64)
        self.nbr = np.zeros(0, np.int32)
        self.x_ref = np.zeros((n, dim))
        self.valid = False
        self.builds = 0

    def invalidate(self) -> None:
        """After particles were reordered: indices in the list no longer name them."""
        self.valid = False

    def update(self, x: np.ndarray) -> None:
        if self.valid and 4.0 * _max_displacement2(x, self.x_ref, self.cells.period) < self.skin**2:
            return
        self.cells.build(x)
        c = self.cells
        r2max = (self.radius + self.skin) ** 2
        self.loops.count_neighbours(x, r2max, c.coord, c.shape, c.start, c.order, self.offsets)
        np.cumsum(self.offsets, out=self.offsets)
        total = int(self.offsets[-1])
        if self.nbr.shape[0] < total:
            self.nbr = np.zeros(int(total * 1.2) + 16, np.int32)
        self.loops.fill_neighbours(x, r2max, c.coord, c.shape, c.start, c.order, self.offsets, self.nbr)
        self.x_ref[:] = x
        self.valid = True
        self.builds += 1
