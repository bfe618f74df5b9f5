"""The fluid's energy budget: kinetic, elastic (of the equation of state), potential (of the
body forces) and their sum, the mechanical energy.

Without walls or forcing the scheme exchanges kinetic and elastic energy exactly and the sum
only falls, by the viscous power and density diffusion. A wave's decay is the decay of the
mechanical energy relative to rest (the first frame, a flat surface, for a standing wave
released at its largest speed): ``mechanical_energy - mechanical_energy[0] + kinetic_energy[0]``.
"""
from sphflow.energy.rates import energy_units
from sphflow.plugin import Options, Variable


class EnergyBudget:
    name = "energy_budget"
    options = Options

    def variables(self, dim, opts):
        unit = energy_units(dim)
        return {
            "elastic_energy": Variable(unit, "elastic energy sum m e(rho) of the equation of state"),
            "potential_energy": Variable(unit, "potential energy sum m phi of the body forces (NaN: no potential)"),
            "mechanical_energy": Variable(unit, "kinetic + elastic + potential energy"),
        }

    def compute(self, frame, opts):
        potential = float("nan") if frame.potential_energy is None else frame.potential_energy
        return {
            "elastic_energy": frame.elastic_energy,
            "potential_energy": potential,
            "mechanical_energy": frame.kinetic_energy() + frame.elastic_energy + potential,
        }


DIAGNOSTIC = EnergyBudget()
