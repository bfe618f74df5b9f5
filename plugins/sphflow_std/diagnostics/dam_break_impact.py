"""The dam break's impact on the far wall (Buchner 2002; Colagrossi & Landrini 2003): the pressure
at a sensor on that wall against Buchner's measured record, and the wall's pressure force.

Both read the far wall where the dummy wall handler sees it, with the probe's corrected Shepard
sum (``pressure_probe.probe_pressure``: what a wall particle at the point would take). The sensor
sits on the wall surface x = tank_length at ``height`` times the column height H (default 160 mm
of H = 600 mm, the centre of Buchner's sensor P1 as TrixiParticles.jl's validation places it);
the force is that pressure integrated up the wall, F = int_0^top p dy, by the midpoint rule at
the particle spacing (dry points read 0), per metre of tank width. Nondimensional as Buchner's
record is: T = t sqrt(g / H), p / (rho0 g H), F / (rho0 g H^2).

``impact_figures`` reduces a record to the three numbers compared with Buchner's:
- impact time: the first T at which p / (rho0 g H) reaches IMPACT_LEVEL (linear between samples),
  from EARLIEST_IMPACT on (before it the record is the sensor's noise: PySPH's digitisation reads
  up to 0.16 there);
- peak: the largest p / (rho0 g H) within PEAK_WINDOW after the impact (the first impact, before
  the plunging jet falls back, T ~ 5.8 in the experiment);
- plateau: the mean of p / (rho0 g H) over PLATEAU_WINDOW (the water piled against the wall,
  between the impact and the jet's return), both records interpolated linearly on one grid.
"""
import numpy as np
from pydantic import Field

from sphflow.plugin import Options, Variable

from .pressure_probe import probe_pressure

IMPACT_LEVEL = 0.1
# Ritter's dry-bed front, 2 sqrt(g H), the fastest a surge runs, needs T = 3.366 / 2 to cover the
# 3.366H from the column to the far wall: no impact comes earlier
EARLIEST_IMPACT = 1.68
PEAK_WINDOW = 1.0
PLATEAU_WINDOW = (3.5, 5.0)
BUCHNER_P1_HEIGHT = 160.0 / 600.0


class ImpactOptions(Options):
    height: float = Field(BUCHNER_P1_HEIGHT, gt=0, description="sensor height on the far wall, in column heights H")


def impact_figures(T: np.ndarray, p: np.ndarray) -> dict[str, float]:
    """Impact time, peak and plateau (the module's definitions) of a nondimensional record."""
    above = np.flatnonzero((p >= IMPACT_LEVEL) & (T >= EARLIEST_IMPACT))
    if above.size == 0 or above[0] == 0:
        return {"impact_time": float("nan"), "peak": float("nan"), "plateau": float("nan")}
    k = above[0]
    impact = float(np.interp(IMPACT_LEVEL, [p[k - 1], p[k]], [T[k - 1], T[k]]))
    window = (T >= impact) & (T <= impact + PEAK_WINDOW)
    grid = np.linspace(*PLATEAU_WINDOW, 151)
    covered = T[0] <= grid[0] and T[-1] >= grid[-1]
    return {"impact_time": impact, "peak": float(p[window].max()),
            "plateau": float(np.interp(grid, T, p).mean()) if covered else float("nan")}


def wall_points(geometry, dx: float) -> np.ndarray:
    """Midpoints of the far wall's surface in steps of dx, floor to the wall's top."""
    y = (np.arange(round(geometry["tank_height"] / dx)) + 0.5) * dx
    return np.column_stack([np.full_like(y, geometry["tank_length"]), y])


class ImpactProbe:
    name = "impact_probe"
    options = ImpactOptions
    scene_data = ("dam_geometry", "impact_reference")

    def variables(self, dim, opts):
        return {
            "impact_time": Variable("1", "T = t sqrt(g / H), H the column height"),
            "impact_pressure": Variable("1", "p / (rho0 g H) on the far wall at the sensor's height"),
            "impact_pressure_reference": Variable("1", "Buchner's (2002) measured p / (rho0 g H) at sensor P1 at T"),
            "far_wall_force": Variable("1", "F / (rho0 g H^2): the far wall's pressure integrated up the wall"),
        }

    def compute(self, frame, opts):
        geo = frame.scene_data["dam_geometry"]
        H, g, dx = geo["column_height"], geo["g"], geo["dx"]
        T = frame.t * np.sqrt(g / H)
        unit = frame.rho0 * g * H

        def pressure(point):
            return probe_pressure(np.asarray(point), frame.x, frame.p, frame.rho, frame.acc_body, frame.h)

        sensor = pressure((geo["tank_length"], opts.height * H)) / unit
        force = sum(pressure(point) for point in wall_points(geo, dx)) * dx / (unit * H)
        ref_T, ref_p = frame.scene_data["impact_reference"]
        reference = float(np.interp(T, ref_T, ref_p)) if ref_T[0] <= T <= ref_T[-1] else float("nan")
        return {"impact_time": T, "impact_pressure": sensor, "impact_pressure_reference": reference,
                "far_wall_force": force}


IMPACT_PROBE = ImpactProbe()
