"""The dam break's measures: the surge front, the column height on the left wall, and the fluid
particles that left the tank. Each reads the tank from the scene's ``dam_geometry`` (a scene
without it refuses the case), since a Frame holds the fluid rows only and not the walls.

Connectivity, so that a splash droplet does not count: the particles within ``band`` spacings
of a wall surface (the floor for the front, the left wall for the height) are sorted along that
wall and walked from the corner; the walk stops at the first gap between consecutive particles
wider than ``gap`` spacings. The measure is the last particle reached plus half a spacing (the
edge of its lattice cell, so the initial column gives exactly L and its height). A droplet that
landed ahead of the front, or a blob thrown above the column, lies behind a gap and is not
reached. A thin tip whose particles spread further apart than ``gap`` dx is cut there too: the
front is that of the fluid still resolved as a connected layer.
"""
import numpy as np
from pydantic import Field

from sphflow.plugin import Options, Variable

# compared from T = 1 (to 1e-6, as a case writes its frame times), as issue 22 asks: before T = 0.83
# only Koshizuka & Oka has points
COMPARED_FROM = 1.0


class ReachOptions(Options):
    band: float = Field(2.0, gt=0, description="particles within this many dx of the wall surface are on it")
    gap: float = Field(2.0, gt=0, description="a wider gap along the wall, in dx, disconnects what lies beyond")


def connected_reach(along: np.ndarray, across: np.ndarray, band: float, gap: float) -> float:
    """The furthest coordinate ``along`` a wall reached from the smallest one through particles
    within ``band`` of the wall (``across`` = distance from its surface) without a gap wider
    than ``gap``; nan when no particle lies in the band."""
    s = np.sort(along[(across >= 0.0) & (across < band)])
    if s.size == 0:
        return float("nan")
    breaks = np.flatnonzero(np.diff(s) > gap)
    return float(s[breaks[0]] if breaks.size else s[-1])


def time_scale(geometry) -> float:
    """sqrt(L / (2 g)): T = t sqrt(2 g / L), Martin & Moyce's time with n^2 = 2."""
    return float(np.sqrt(geometry["L"] / (2.0 * geometry["g"])))


def mean_reference(series: dict, T: float) -> float:
    """The experiments' mean Z at T: each series interpolated linearly where it covers T (no
    extrapolation); nan where none does."""
    values = [np.interp(T, t, z) for t, z in series.values() if t[0] <= T <= t[-1]]
    return float(np.mean(values)) if values else float("nan")


class SurgeFront:
    name = "surge_front"
    options = ReachOptions
    scene_data = ("dam_geometry", "front_reference")

    def variables(self, dim, opts):
        return {
            "surge_time": Variable("1", "T = t sqrt(2 g / L)"),
            "surge_front": Variable("1", "Z = x_front / L: the furthest floor particle connected to the column"),
            "surge_front_reference": Variable("1", "the experiments' mean Z at T (Martin & Moyce 1952, Koshizuka & Oka 1996)"),
            "surge_front_error": Variable("1", "Z / (experiments' mean Z) - 1 from T = 1 while that mean is short of the far wall",
                                          error_of="the measured fronts of Martin & Moyce (1952) and Koshizuka & Oka (1996)"),
        }

    def compute(self, frame, opts):
        geo = frame.scene_data["dam_geometry"]
        dx, L = geo["dx"], geo["L"]
        reach = connected_reach(frame.x[:, 0], frame.x[:, 1], opts.band * dx, opts.gap * dx)
        Z = (reach + 0.5 * dx) / L
        T = frame.t / time_scale(geo)
        ref = mean_reference(frame.scene_data["front_reference"], T)
        # once the experiments' front passes the far wall's position the tank stops ours: no comparison
        compared = T >= COMPARED_FROM - 1e-6 and ref < geo["tank_length"] / L
        error = Z / ref - 1.0 if compared else float("nan")
        return {"surge_time": T, "surge_front": Z, "surge_front_reference": ref, "surge_front_error": error}


class ColumnHeight:
    name = "column_height"
    options = ReachOptions
    scene_data = ("dam_geometry",)

    def variables(self, dim, opts):
        return {"column_height": Variable("1", "H / L: the top of the water on the left wall connected to the floor")}

    def compute(self, frame, opts):
        geo = frame.scene_data["dam_geometry"]
        dx = geo["dx"]
        reach = connected_reach(frame.x[:, 1], frame.x[:, 0], opts.band * dx, opts.gap * dx)
        return {"column_height": (reach + 0.5 * dx) / geo["L"]}


class ParticlesOutside:
    """Fluid particles past a wall surface (x = 0, x = tank_length, y = 0, and in a 3D slab
    between side walls z = 0 and z = depth) or out over an end wall, and how deep the deepest is
    past its wall surface, in dx: the first wall layer's centres lie 0.5 dx behind the surface,
    so a depth of 0.5 means a particle got among them."""

    name = "particles_outside"
    options = Options
    scene_data = ("dam_geometry",)

    def variables(self, dim, opts):
        return {"particles_outside": Variable("1", "fluid particles beyond a wall surface or over an end wall's top"),
                "wall_penetration": Variable("1", "deepest fluid particle past a wall surface, in dx (0: none)")}

    def compute(self, frame, opts):
        geo = frame.scene_data["dam_geometry"]
        x, y = frame.x[:, 0], frame.x[:, 1]
        faces = [-x, x - geo["tank_length"], -y]
        if geo.get("side_walls_depth") is not None:
            faces += [-frame.x[:, 2], frame.x[:, 2] - geo["side_walls_depth"]]
        past = np.column_stack(faces)  # > 0: beyond that surface
        return {"particles_outside": int(np.count_nonzero(past.max(axis=1) > 0.0)),
                "wall_penetration": float(max(past.max(), 0.0) / geo["dx"])}


SURGE_FRONT = SurgeFront()
COLUMN_HEIGHT = ColumnHeight()
PARTICLES_OUTSIDE = ParticlesOutside()
