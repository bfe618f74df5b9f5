"""The run against the scene's exact solution over time (the rotating patch has one).

Records the exact E_k, dE_k/dt = -int 2 mu D:D and the Morris-limit rate -mu int |grad u|^2 of
the continuum at each output time, and the relative errors of the SPH E_k and viscous power.

The E_k error is the gap (E_k/E_k(0))_SPH / (E_k/E_k(0))_reference - 1, each side over its own
t = 0 value, so the lattice's quadrature of E_k(0) does not count as an error; it is the number
``sphflow report`` shows and its time-to-accuracy front ranks runs by. The SPH E_k(0) is the
frame's ``start_energy`` (of the built state, so a resumed run has the same).
"""
from sphflow.energy.rates import energy_units, power_units
from sphflow.plugin import Options, Variable


class Reference:
    name = "reference"
    options = Options
    needs_reference = True

    def variables(self, dim, opts):
        exact = "the scene's reference over time (its reference_source)"
        return {
            "kinetic_energy_exact": Variable(energy_units(dim), "exact kinetic energy of the scene's solution"),
            "dEk_dt_exact": Variable(power_units(dim), "exact dE_k/dt = -int 2 mu D:D of the scene's solution"),
            "morris_rate_exact": Variable(power_units(dim), "-mu int |grad u|^2 on the exact field"),
            "kinetic_energy_error": Variable("1", "(E_k/E_k(0)) / (E_k/E_k(0)) exact - 1", error_of=exact),
            "viscous_power_error": Variable("1", "P_V / (dE_k/dt exact) - 1", error_of=exact),
        }

    def compute(self, frame, opts):
        exact = frame.reference_at(frame.t)
        ek, pv = frame.kinetic_energy(), frame.power(frame.acc_viscous)
        return {
            "kinetic_energy_exact": exact["kinetic_energy"],
            "dEk_dt_exact": exact["dEk_dt"],
            "morris_rate_exact": exact["morris_rate"],
            "kinetic_energy_error": kinetic_energy_gap(ek, frame.start_energy["kinetic"], exact["kinetic_energy"],
                                                       frame.reference_at(0.0)["kinetic_energy"]),
            "viscous_power_error": _relative_error(pv, exact["dEk_dt"]),
        }


def kinetic_energy_gap(ek, ek0, exact, exact0):
    """(ek / ek0) / (exact / exact0) - 1: the gap of E_k's decay to the reference's; NaN where a
    ratio has no meaning (no motion at t = 0)."""
    return _relative_error(ek / ek0, exact / exact0) if ek0 != 0 and exact0 != 0 else float("nan")


def _relative_error(value, exact):
    """value / exact - 1; NaN for an exact 0 (an inviscid run's viscous power), where it has no meaning."""
    return value / exact - 1.0 if exact != 0 else float("nan")


DIAGNOSTIC = Reference()
