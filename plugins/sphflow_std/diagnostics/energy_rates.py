"""The rates of the energy budget: where d(E_k + E_el)/dt goes, term by term, and their time
integrals over every step of the run.

A fluid-fluid pair's pressure power and elastic rate cancel exactly (sphflow.plugin.budget_rates
says why), so what is left of d(E_k + E_el)/dt is

    viscous_power_fluid + wall_work_rate + diffusion_elastic_rate + body_power

with the walls' work the fluid-wall pairs' pressure power, their elastic rate (continuity with
the wall's own velocity: a sliding lid works through it) and their viscous power.
``rate_identity_residual`` is sum m u.a + sum m (p / rho^2) drho less these terms: round-off,
a check of the identity at every frame. For a potential phi(x) the body power is -dE_pot/dt.
Each term's ``<name>_integral`` is its integral from t = 0 over the steps (``step_integrals``:
every right-hand side is sampled, sphflow/energy/rate_integrals.py); ``sphflow budget RUN.nc`` closes
the run with them. Particle shifting changes the state between steps: ``shifting_work_integral``
and ``shifting_potential_integral`` sum what the shifts changed of E_k + E_el and of E_pot from
t = 0 (0 for a run without shifting).
"""
from sphflow.energy.rates import BUDGET_TERMS, energy_units, power_units
from sphflow.plugin import Options, Variable
from sphflow.energy.rate_integrals import SHIFTING_TERMS

RATES = {
    "viscous_power_fluid": "viscous power of the fluid-fluid pairs",
    "wall_viscous_power": "viscous power of the fluid-wall pairs on the fluid",
    "wall_pressure_power": "pressure power of the fluid-wall pairs on the fluid",
    "wall_elastic_rate": "elastic energy rate sum m p/rho^2 drho of the fluid-wall continuity pairs",
    "diffusion_elastic_rate": "elastic energy rate sum m p/rho^2 drho of density diffusion",
    "body_power": "power of the body forces sum m u.g",
}
SHIFTS = {
    "shifting_work": "change of E_k + E_el by particle shifting (its velocity and density corrections)",
    "shifting_potential": "change of the potential energy by particle shifting (its moved positions)",
}
TOTALS = {
    "wall_work_rate": "the walls' work on the fluid: wall viscous + pressure power + wall elastic rate",
    "elastic_rate": "rate of change of the elastic energy sum m p/rho^2 drho (all terms)",
    "rate_identity_residual": "sum m u.a + elastic_rate less the budget's terms (round-off)",
}


class EnergyRates:
    name = "energy_rates"
    options = Options
    step_integrals = True

    def variables(self, dim, opts):
        out = {name: Variable(power_units(dim), text) for name, text in {**RATES, **TOTALS}.items()}
        out.update({f"{name}_integral": Variable(energy_units(dim), f"time integral from t = 0 over the steps: {text}")
                    for name, text in RATES.items()})
        out.update({f"{name}_integral": Variable(energy_units(dim), f"sum from t = 0 over the steps: {text}")
                    for name, text in SHIFTS.items()})
        return out

    def compute(self, frame, opts):
        out = frame.budget_rates()
        out["wall_work_rate"] = out["wall_viscous_power"] + out["wall_pressure_power"] + out["wall_elastic_rate"]
        out["elastic_rate"] = frame.elastic_rate(frame.drho)
        accounted = sum(out[name] for name in BUDGET_TERMS)
        out["rate_identity_residual"] = frame.power(frame.acc) + out["elastic_rate"] - accounted
        names = BUDGET_TERMS + SHIFTING_TERMS
        out.update({f"{name}_integral": float(value) for name, value in zip(names, frame.rate_integrals, strict=True)})
        return out


DIAGNOSTIC = EnergyRates()
