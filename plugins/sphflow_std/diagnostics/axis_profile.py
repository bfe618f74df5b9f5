"""A quantity sampled along a straight segment, recorded as a profile over the arc length s.

Each sample point takes the value of the particle nearest to it (no smoothing), so on a
lattice-aligned line the profile shows the particles' own values: exactly what the paper's
figure 6 plots, <div V>_y along the symmetry axis of the stretching square. Points farther
than ``max_gap`` particle spacings from every particle (outside the fluid) record NaN.
"""
from typing import Literal

import numpy as np
from numba import njit, prange
from pydantic import Field

from sphflow.plugin import Options, Variable

QUANTITIES = {
    "div_V": ("kg m-2 s-2", "SPH viscous term <div V> = rho a_visc, component"),
    "acc_viscous": ("m s-2", "viscous acceleration, component"),
    "acc": ("m s-2", "total acceleration, component"),
    "v": ("m s-1", "velocity, component"),
    "p": ("Pa", "pressure"),
    "rho": ("kg m-3", "density"),
}


class AxisProfileOptions(Options):
    quantity: Literal["div_V", "acc_viscous", "acc", "v", "p", "rho"] = "div_V"
    component: int = Field(1, ge=0, le=2, description="vector component (0 = x)")
    start: tuple[float, ...] = (0.0, -0.5)
    end: tuple[float, ...] = (0.0, 0.5)
    points: int = Field(201, ge=2, le=100_000)
    label: str = Field("axis", pattern=r"^[A-Za-z][A-Za-z0-9_]*$")
    max_gap: float = Field(1.0, gt=0, description="largest distance to a particle, in units of h")


@njit(parallel=True, cache=True)
def _nearest(points, x):
    """Index of the particle nearest to each point and its distance (brute force: few points)."""
    idx = np.empty(points.shape[0], np.int64)
    dist = np.empty(points.shape[0])
    for a in prange(points.shape[0]):
        best, best_d2 = -1, np.inf
        for i in range(x.shape[0]):
            d2 = 0.0
            for k in range(x.shape[1]):
                d2 += (x[i, k] - points[a, k]) ** 2
            if d2 < best_d2:
                best, best_d2 = i, d2
        idx[a], dist[a] = best, np.sqrt(best_d2)
    return idx, dist


class AxisProfile:
    name = "axis_profile"
    options = AxisProfileOptions

    def _points(self, opts, dim):
        start, end = np.asarray(opts.start, float), np.asarray(opts.end, float)
        if start.size != dim or end.size != dim:
            raise ValueError(f"axis_profile: start and end need {dim} coordinates")
        s = np.linspace(0.0, float(np.linalg.norm(end - start)), opts.points)
        direction = (end - start) / max(s[-1], 1e-300)
        return s, start + s[:, None] * direction

    def _name(self, opts):
        vector = opts.quantity not in ("p", "rho")
        return f"{opts.label}_{opts.quantity}" + (f"_{'xyz'[opts.component]}" if vector else "")

    def variables(self, dim, opts):
        s, _ = self._points(opts, dim)
        units, long_name = QUANTITIES[opts.quantity]
        return {self._name(opts): Variable(units, f"{long_name} along {opts.start} -> {opts.end} (nearest particle)",
                                           coords={f"{opts.label}_s": s})}

    def compute(self, frame, opts):
        _, points = self._points(opts, frame.dim)
        field = {
            "div_V": lambda: frame.rho[:, None] * frame.acc_viscous,
            "acc_viscous": lambda: frame.acc_viscous,
            "acc": lambda: frame.acc,
            "v": lambda: frame.v,
            "p": lambda: frame.p,
            "rho": lambda: frame.rho,
        }[opts.quantity]()
        values = field[:, opts.component] if field.ndim == 2 else field
        idx, dist = _nearest(points, frame.x)
        out = values[idx].astype(float)
        out[dist > opts.max_gap * frame.h] = np.nan
        return {self._name(opts): out}


DIAGNOSTIC = AxisProfile()
