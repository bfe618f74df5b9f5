"""The rates of the energy budget: where d(E_k + E_el)/dt goes, term by term.

With the pressure term -(1/rho_i) sum_j (p_i + p_j) V_j grad_i W_ij and the continuity rate
rho_i sum_j V_j u_ij . grad_i W_ij over the same pairs, a fluid-fluid pair's pressure power and
its elastic rate sum m (p / rho^2) drho cancel exactly (swap i and j in either double sum). What
is left of d(E_k + E_el)/dt is

    viscous_power_fluid + wall_work_rate + diffusion_elastic_rate + body_power

with the walls' work the fluid-wall pairs' pressure power, their elastic rate (continuity
with the wall's own velocity: a sliding lid works through it) and their viscous power.
``rate_identity_residual`` is sum m u.a + sum m (p / rho^2) drho less these terms: round-off,
a check of the identity at every frame. For a potential phi(x) the body power is -dE_pot/dt;
the time-integrated closing is ``sphflow budget RUN.nc`` (sphflow/budget.py).
"""
from sphflow.plugin import Options, Variable, power_units

RATES = {
    "viscous_power_fluid": "viscous power of the fluid-fluid pairs",
    "wall_viscous_power": "viscous power of the fluid-wall pairs on the fluid",
    "wall_pressure_power": "pressure power of the fluid-wall pairs on the fluid",
    "wall_elastic_rate": "elastic energy rate sum m p/rho^2 drho of the fluid-wall continuity pairs",
    "wall_work_rate": "the walls' work on the fluid: wall viscous + pressure power + wall elastic rate",
    "diffusion_elastic_rate": "elastic energy rate sum m p/rho^2 drho of density diffusion",
    "body_power": "power of the body forces sum m u.g",
    "elastic_rate": "rate of change of the elastic energy sum m p/rho^2 drho (all terms)",
    "rate_identity_residual": "sum m u.a + elastic_rate less the terms above (round-off)",
}


def _power(frame, acc):
    return 0.0 if acc is None else frame.power(acc)


def _elastic(frame, drho):
    return 0.0 if drho is None else frame.elastic_rate(drho)


class EnergyRates:
    name = "energy_rates"
    options = Options

    def variables(self, dim, opts):
        return {name: Variable(power_units(dim), text) for name, text in RATES.items()}

    def compute(self, frame, opts):
        wall_viscous = _power(frame, frame.acc_wall_viscous)
        out = {
            "viscous_power_fluid": frame.power(frame.acc_viscous) - wall_viscous,
            "wall_viscous_power": wall_viscous,
            "wall_pressure_power": _power(frame, frame.acc_wall_pressure),
            "wall_elastic_rate": _elastic(frame, frame.drho_wall),
            "diffusion_elastic_rate": _elastic(frame, frame.drho_diffusion),
            "body_power": _power(frame, frame.acc_body),
            "elastic_rate": frame.elastic_rate(frame.drho),
        }
        out["wall_work_rate"] = out["wall_viscous_power"] + out["wall_pressure_power"] + out["wall_elastic_rate"]
        accounted = out["viscous_power_fluid"] + out["wall_work_rate"] + out["diffusion_elastic_rate"] + out["body_power"]
        out["rate_identity_residual"] = frame.power(frame.acc) + out["elastic_rate"] - accounted
        return out


DIAGNOSTIC = EnergyRates()
