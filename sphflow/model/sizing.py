"""The sizes of a model its refusals and compose share: h/dx, the best kernel sum a count of
particles can reach, the smallest resolution that reaches it, wall layers, the machine's memory.

No numba here: ``sphflow validate`` sizes a case without loading the pair loop.
"""
from __future__ import annotations

import math
import os
from typing import TYPE_CHECKING

import numpy as np

from ..case.messages import refuse

if TYPE_CHECKING:
    from .compose import Model
    from ..case.schema import Case

MAX_PARTICLES = 2**31 - 1  # the neighbour list indexes particles with int32
# A particle on a flat free surface has half its kernel support filled (kernel sum 0.5). A body
# in which no particle can do even that, however its particles are arranged, has no interior
# for SPH sums to approximate: its resolution is refused.
MIN_KERNEL_SUM = 0.5
VERLET_SKIN = 0.1  # = neighbors.SKIN (not imported here: it loads numba)


def h_over_dx(case: Case, kernel, scene, dx: float) -> float:
    """The case's h/dx (the kernel's default if unset), grown by ``discretization.h_scaling``."""
    d = case.discretization
    ratio = d.h_over_dx or kernel.default_h_over_dx
    if d.h_scaling is None:
        return ratio
    try:
        dx_ref = float(scene.spacing(case.scene.opts, d.h_scaling.reference_resolution))
    except Exception as exc:
        raise refuse(case, "discretization.h_scaling", f"scene '{case.scene.name}' has no spacing at "
                     f"reference_resolution = {d.h_scaling.reference_resolution} ({exc.__class__.__name__}: "
                     f"{exc})") from None
    return ratio * (dx_ref / dx) ** (1.0 - d.h_scaling.exponent)


def ball_volume(dim: int) -> float:
    return math.pi ** (dim / 2) / math.gamma(dim / 2 + 1)


def best_kernel_sum(kernel, dim: int, h_over_dx: float, n: int) -> float:
    """The largest kernel sum sum_j W_ij dx^dim (the Shepard sum, 1 for a filled support) that
    any particle can have among ``n`` particles on a lattice of spacing dx: the sum over the n
    lattice points nearest to it (the kernels are radially non-increasing)."""
    if n <= 0:
        return 0.0
    radius = kernel.support * h_over_dx  # in units of dx
    if n >= ball_volume(dim) * (radius + 1.0) ** dim:
        return 1.0  # the n nearest points fill the whole support
    reach = min(radius, (n / ball_volume(dim)) ** (1.0 / dim) + 2.0)
    m = int(math.floor(reach))
    axis = np.arange(-m, m + 1)
    grids = np.meshgrid(*([axis] * dim), indexing="ij")
    r2 = sum(g.astype(np.int64) ** 2 for g in grids).ravel()
    shells, counts = np.unique(r2, return_counts=True)  # sorted by distance
    w = getattr(kernel.w, "py_func", kernel.w)  # the plain function: no compilation for a check
    weights = np.array([w(math.sqrt(float(q2)) / h_over_dx, dim) for q2 in shells]) / h_over_dx**dim
    taken = np.minimum(counts, np.maximum(n - (np.cumsum(counts) - counts), 0))
    return float(np.sum(taken * weights))


def physical_memory() -> int | None:
    try:
        return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (ValueError, OSError, AttributeError):
        return None


def layers_for(support: float, h: float, dx: float) -> int:
    """Layers of wall particles that fill a kernel support of ``support`` h beyond a wall."""
    return math.ceil(support * h / dx - 1e-9)


def min_resolution(model: Model, ratio: float) -> int | None:
    """The smallest resolution whose particles pass MIN_KERNEL_SUM (None beyond 1e5 particles or 1000)."""
    kernel = model.kernel.plugin
    layers = {"wall_layers": layers_for(kernel.support, ratio, 1.0)} if hasattr(model.scene, "wall_layers") else {}
    for res in range(1, 1001):
        n = int(model.scene.n_particles(model.case.scene.opts, res, **layers))
        if n > 100_000:
            return None
        if best_kernel_sum(kernel, model.dim, ratio, n) >= MIN_KERNEL_SUM:
            return res
    return None
