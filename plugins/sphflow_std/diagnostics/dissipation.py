"""The two theoretical dissipation rates on the particles' own velocity field.

-2 mu int D:D dV is the Navier-Stokes dissipation (what MG converges to); -mu int |grad u|^2 dV
is what the Morris operator dissipates. They differ by a surface term (PHYSICS.md 4.4, 5.3).
The gradient is the renormalised SPH one, exact for linear fields even at the free surface.
"""
import numpy as np

from sphflow.energy.rates import power_units
from sphflow.plugin import Options, Variable


class Dissipation:
    name = "dissipation"
    options = Options

    def variables(self, dim, opts):
        return {
            "dissipation_2muDD": Variable(power_units(dim), "-2 mu int D:D dV from the particle velocity field"),
            "dissipation_mu_gradu2": Variable(power_units(dim), "-mu int |grad u|^2 dV from the particle velocity field"),
        }

    def compute(self, frame, opts):
        grad = frame.velocity_gradient()
        strain = 0.5 * (grad + grad.transpose(0, 2, 1))
        vol = frame.volume
        return {
            "dissipation_2muDD": -2.0 * frame.mu * float(np.sum(vol * np.sum(strain**2, axis=(1, 2)))),
            "dissipation_mu_gradu2": -frame.mu * float(np.sum(vol * np.sum(grad**2, axis=(1, 2)))),
        }


DIAGNOSTIC = Dissipation()
