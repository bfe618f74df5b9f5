"""Energy budget: E_k, its SPH rate dE_k/dt = sum m u.a, and the viscous power P_V.

P_V = sum_i m_i u_i . a_visc_i is the paper's "dEk/dt evaluated using <div V>" (PHYSICS.md 2).
"""
from sphflow.energy.rates import energy_units, power_units
from sphflow.plugin import Options, Variable


class Energy:
    name = "energy"
    options = Options

    def variables(self, dim, opts):
        return {
            "kinetic_energy": Variable(energy_units(dim), "kinetic energy 1/2 sum m |u|^2"),
            "dEk_dt": Variable(power_units(dim), "rate of change of kinetic energy sum m u.a (all terms)"),
            "viscous_power": Variable(power_units(dim), "viscous power P_V = sum m u.a_visc"),
        }

    def compute(self, frame, opts):
        return {
            "kinetic_energy": frame.kinetic_energy(),
            "dEk_dt": frame.power(frame.acc),
            "viscous_power": frame.power(frame.acc_viscous),
        }


DIAGNOSTIC = Energy()
