"""Pressure at fixed points, interpolated from the fluid as a dummy wall particle takes it.

At each probe point x_k, over the fluid particles f within 2h (h the case's smoothing length):

    p(x_k) = [sum_f W_kf p_f + sum_f W_kf rho_f g . (x_k - x_f)] / sum_f W_kf ,
    W_kf = (1 - q/2)^4 (2q + 1), q = |x_k - x_f| / h   (the Wendland C2 shape; its constant cancels)

a Shepard sum with the hydrostatic correction of the body force g (the frame's ``acc_body``; none
without a body force), i.e. Adami, Hu & Adams (2012) eq. 27 for a wall particle at rest at x_k.
So a probe on a wall surface reads what the wall handler would give a wall particle there, and a
probe inside the fluid the kernel average of its neighbours' pressures. Frames hold no wall
particles, so walls do not enter the sum (as they do not in the wall handler's). A probe with no
fluid within 2h reads 0 (dry: the gauge pressure of the empty space above a free surface).
In a scene with walls a point outside the box of its particles, or inside a wall, is refused
before the run (``sphflow.model.checks.sampled_points_inside_the_domain``).
"""
import numpy as np
from pydantic import Field, field_validator

from sphflow.plugin import Options, Variable


class ProbeOptions(Options):
    points: list[list[float]] = Field(min_length=1, description="probe positions [m], one list of dim numbers each")

    @field_validator("points")
    @classmethod
    def _finite_and_alike(cls, points):
        if len({len(p) for p in points}) != 1 or not all(np.isfinite(p).all() for p in points):
            raise ValueError("every probe needs the same number of finite coordinates")
        return points


def wendland_shape(q: np.ndarray) -> np.ndarray:
    """(1 - q/2)^4 (2q + 1) for q < 2, else 0: the Wendland C2 kernel without its constant."""
    a = np.clip(1.0 - 0.5 * q, 0.0, None)
    return a**4 * (2.0 * q + 1.0)


def probe_pressure(point, x, p, rho, g, h) -> float:
    """The corrected Shepard sum at one point (the module's formula), g the body-force acceleration
    of each particle (None: no body force); 0 where no fluid is within 2h."""
    r = point - x
    weights = wendland_shape(np.sqrt((r * r).sum(axis=1)) / h)
    total = weights.sum()
    if total <= 0.0:
        return 0.0
    hydrostatic = 0.0 if g is None else float(np.sum(weights * rho * (r * g).sum(axis=1)))
    return (float(np.sum(weights * p)) + hydrostatic) / total


class PressureProbe:
    name = "pressure_probe"
    options = ProbeOptions

    def points(self, opts):
        """The fixed points it samples, which sphflow's checks keep inside the domain."""
        return opts.points

    def variables(self, dim, opts):
        if len(opts.points[0]) != dim:  # refused before the run by sphflow's checks
            raise ValueError(f"probe points have {len(opts.points[0])} coordinates for a {dim}D case")
        return {f"pressure_probe_{k}": Variable("Pa", f"pressure at {tuple(point)} m (Shepard sum within 2h)")
                for k, point in enumerate(opts.points)}

    def compute(self, frame, opts):
        g = frame.acc_body
        return {f"pressure_probe_{k}": probe_pressure(np.asarray(point), frame.x, frame.p, frame.rho, g, frame.h)
                for k, point in enumerate(opts.points)}


DIAGNOSTIC = PressureProbe()
