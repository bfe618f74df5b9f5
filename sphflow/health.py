"""Run-time health checks: a run that goes unstable stops as *diverged* and says why."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class Diverged(RuntimeError):
    check: str
    detail: str
    cause: str

    def __str__(self) -> str:
        return f"{self.check}: {self.detail}. Likely cause: {self.cause}"


class HealthMonitor:
    """Checks after every step: finite state, density within a band, bounded extent, dt."""

    def __init__(self, rho0: float, max_density_deviation: float, max_extent_growth: float, x0: np.ndarray, dt0: float):
        self.rho0 = rho0
        self.band = max_density_deviation
        extent = np.ptp(x0, axis=0).max() if x0.shape[0] > 1 else 0.0
        self.max_extent = max_extent_growth * max(extent, 1e-300)
        self.min_dt = 1e-6 * dt0

    def check(self, x: np.ndarray, v: np.ndarray, rho: np.ndarray, dt: float) -> None:
        if not (np.isfinite(x).all() and np.isfinite(v).all() and np.isfinite(rho).all()):
            raise Diverged("non-finite state", "a position, velocity or density is NaN or infinite",
                           "time step too large for the sound speed (lower time.cfl) or a tensile instability")
        dev = np.abs(rho / self.rho0 - 1.0).max() if rho.size else 0.0
        if dev > self.band:
            raise Diverged("density band", f"max |rho/rho0 - 1| = {dev:.3g} > {self.band:.3g}",
                           "fluid.c0 too small for the flow's speeds and pressures, or a tensile instability")
        if x.shape[0] > 1 and np.ptp(x, axis=0).max() > self.max_extent:
            raise Diverged("extent", f"the particles spread over more than {self.max_extent:.3g} m",
                           "particles ejected by an unstable step (lower time.cfl, raise resolution)")
        if dt < self.min_dt:
            raise Diverged("time step", f"dt = {dt:.3g} s collapsed below {self.min_dt:.3g} s",
                           "velocities or body forces grew without bound")
