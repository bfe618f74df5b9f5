"""The force the walls exert on the fluid, and the power they put into it.

Fluid-fluid pair forces cancel in sum (the pressure gradient and viscous operators conserve
linear momentum), so the walls' force on the fluid is F_wall = sum_i m_i (a_i - g_i) over the
fluid, exactly. A tank at rest carries the weight of its water (F_wall = -M g); a channel's
walls balance the driving force once the flow is steady. ``surface_power`` is the total
non-body power sum m u . (a - g): the wall pairs' power plus the fluid's own (pressure,
viscous). The walls' work alone, their pressure and viscous pairs and their share of the
elastic rate, is the ``energy_rates`` diagnostic's ``wall_work_rate``.
"""
import numpy as np

from sphflow.energy.rates import power_units
from sphflow.plugin import Options, Variable


def _force_units(dim):
    return "N" if dim == 3 else f"N m-{3 - dim}"


class WallForce:
    name = "wall_force"
    options = Options

    def variables(self, dim, opts):
        out = {f"wall_force_{'xyz'[k]}": Variable(_force_units(dim), f"force of the walls on the fluid, {'xyz'[k]}")
               for k in range(dim)}
        out["surface_power"] = Variable(power_units(dim), "sum m u . (a - g): power of all but the body forces")
        return out

    def compute(self, frame, opts):
        a = frame.acc if frame.acc_body is None else frame.acc - frame.acc_body
        force = (frame.m[:, None] * a).sum(axis=0)
        out = {f"wall_force_{'xyz'[k]}": float(force[k]) for k in range(frame.dim)}
        out["surface_power"] = frame.power(a)
        return out


DIAGNOSTIC = WallForce()
