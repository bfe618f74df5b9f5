"""How reliably the shifting pass finds a free surface: its kernel-sum threshold
(sphflow.loop.shifting.FREE_SURFACE_SUM) beside Marrone et al.'s eigenvalue test (J. Comput. Phys.
229, 3652, 2010: lambda_min of B_i = sum_j (r_j - r_i) (x) grad W_ij V_j below 0.2 is surface,
0.2-0.75 a candidate decided by the scan of the umbrella region around the normal), 2D.

The truth is Lagrangian: a smooth free-surface flow keeps its surface particles on the surface,
so the particles of the outer row of the initial arrangement (depth 0) are the surface at every
time, and the next row (depth 1) may come up to it where the flow stretches the surface.
A run's snapshots give the state; each row of the table counts, for one method, the outer-row
particles found and missed, and the particles found from depth 1 and from depth >= 2.

    python benchmarks/free_surface_detection.py RUN.nc [RUN.nc ...]

RUN.nc: a run with snapshots (output.snapshots: true) of the stretching square, the rotating
patch or the hydrostatic tank; its first and last snapshots are checked.
"""
from __future__ import annotations

import sys
import tempfile
from pathlib import Path

import numpy as np
import xarray as xr
from scipy.spatial import cKDTree

from sphflow.model.compose import compose
from sphflow.case.load import load_case
from sphflow.io.output import snapshots
from sphflow.loop.shifting import FREE_SURFACE_SUM
from sphflow.run.simulation import Simulation


def initial_depth(scene: str, x0: np.ndarray, opts, dx: float) -> np.ndarray:
    """Rows from the free surface of each fluid particle in the initial arrangement."""
    if scene == "square_patch":
        gap = 0.5 * opts.L - np.abs(x0).max(axis=1)
    elif scene == "circular_patch":
        gap = opts.R - np.sqrt((x0**2).sum(axis=1))
    elif scene == "hydrostatic_tank":
        gap = opts.H - x0[:, 1]
    else:
        raise SystemExit(f"no free-surface truth for scene {scene}")
    return np.rint(gap / dx - 0.5).astype(int)


def marrone(x: np.ndarray, vol: np.ndarray, nf: int, h: float, dw, support: float) -> np.ndarray:
    """Marrone et al.'s surface particles among the nf fluid rows of x (walls after them)."""
    tree = cKDTree(x)
    surface = np.zeros(nf, bool)
    for i in range(nf):
        j = np.array([k for k in tree.query_ball_point(x[i], support * h) if k != i])
        r = x[j] - x[i]  # r_j - r_i
        d = np.sqrt((r**2).sum(axis=1))
        slope = np.array([dw(q, 2) for q in d / h]) / h**3  # dW/dr
        grad = -(slope / d)[:, None] * r * vol[j, None]  # V_j grad_i W_ij
        b = np.einsum("ja,jb->ab", r, grad)
        lam = np.linalg.eigvalsh(0.5 * (b + b.T)).min()
        if lam < 0.2:
            surface[i] = True
        elif lam <= 0.75:
            nu = -np.linalg.solve(b.T, grad.sum(axis=0)) if abs(np.linalg.det(b)) > 1e-12 else -grad.sum(axis=0)
            n = nu / np.linalg.norm(nu)
            tau = np.array([-n[1], n[0]])
            rt = x[j] - (x[i] + h * n)
            far = (d >= np.sqrt(2) * h) & (np.sqrt((rt**2).sum(axis=1)) < h)
            near = (d < np.sqrt(2) * h) & (np.abs(rt @ n) + np.abs(rt @ tau) < h)
            surface[i] = not np.any(far | near)
    return surface


def check(path: str) -> None:
    with xr.open_dataset(path) as ds, tempfile.TemporaryDirectory() as tmp:
        (Path(tmp) / "case.yaml").write_text(ds.attrs["case"])
        case = load_case(Path(tmp) / "case.yaml", {"physics.shifting": {"name": "fickian", "free_surface": True}})
        sim = Simulation(compose(case))
        P, model = sim.particles, sim.model
        kernel = model.kernel.plugin
        dw = kernel.dw
        snaps = snapshots(ds)
        depth = initial_depth(case.scene.name, snaps["x"].values[0, : P.n_fluid], case.scene.opts, model.dx)
        outer = depth == 0
        for k in (0, snaps.sizes["snapshot_time"] - 1):
            P.x[:], P.v[:], P.rho[:] = (snaps[name].values[k] for name in ("x", "v", "rho"))  # creation order, fluid first
            sim.rhs_fn.neighbours.invalidate()
            found = {f"kernel sum < {FREE_SURFACE_SUM}": sim.shifter.surface_zone(P.x, P.v, P.rho, P.m) == 2,
                     "Marrone lambda + scan": marrone(P.x, P.m / P.rho, P.n_fluid, model.h, dw, kernel.support)}
            for name, hit in found.items():
                print(f"{Path(path).name} t = {float(snaps['snapshot_time'].values[k]):5.2f}  {name:22s} outer row {outer.sum():4d}: "
                      f"found {np.sum(hit & outer):4d} missed {np.sum(outer & ~hit):4d} | found at depth 1: "
                      f"{np.sum(hit & (depth == 1)):4d}, at depth >= 2: {np.sum(hit & (depth >= 2)):4d}")


if __name__ == "__main__":
    for arg in sys.argv[1:]:
        check(arg)
