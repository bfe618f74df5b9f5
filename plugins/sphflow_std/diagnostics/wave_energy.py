"""A standing wave's energy against the exact linear damped mode's, both with their 2-omega
oscillation (relative amplitude about rate / (2 omega): 0.035 at wave Reynolds number 50).

Two measures, each normalised by its own start, so the lattice's quadrature of E_k(0) is no error:

* ``mode_energy`` = M (B^2 + (dB/dt)^2 / omega^2) / 2, the oscillator energy of the fluid's
  velocity and acceleration projected on the scene's mode shape s (B = sum m u.s / M,
  dB/dt = sum m a.s / M, M = sum m s.s), against the same quantity of the exact mode. It is the
  wave's mechanical energy for a pure mode, and blind to motions orthogonal to s.
* ``wave_energy`` = E_k + (elastic + potential) - (elastic + potential at t = 0): the mechanical
  energy relative to rest (the flat start), against the exact mode's E(t)/E(0). It counts
  everything, also the acoustic energy the start releases (the hydrostatic lattice is not the
  particles' equilibrium, and the walls' extrapolated pressure is not conservative), which at
  a k = 0.03 is as large as the wave's own: read it as the budget, not as the wave's decay.
"""
import numpy as np

from sphflow.energy.rates import energy_units
from sphflow.plugin import Options, Variable

EXACT = "the exact linear damped normal mode's energy history"


class WaveEnergy:
    name = "wave_energy"
    options = Options
    needs_reference = True
    scene_fields = ("mode_shape",)

    def variables(self, dim, opts):
        unit = energy_units(dim)
        return {
            "mode_energy": Variable(unit, "M (B^2 + (dB/dt)^2 / omega^2) / 2 of the velocity's projection B on the mode shape"),
            "mode_energy_error": Variable("1", "mode_energy over the exact mode's, each over its start, - 1", error_of=EXACT),
            "wave_energy": Variable(unit, "mechanical energy above that of the start, plus E_k(0)"),
            "wave_energy_error": Variable("1", "wave_energy over the exact mode's E(t)/E(0) E_k(0), - 1", error_of=EXACT),
        }

    def compute(self, frame, opts):
        exact, start = frame.reference_at(frame.t), frame.start_energy
        s = frame.scene_field("mode_shape", frame.x, frame.t)
        mass = float(np.sum(frame.m[:, None] * s * s))
        b, db = (float(np.sum(frame.m[:, None] * f * s)) / mass for f in (frame.v, frame.acc))
        mode = 0.5 * mass * (b * b + (db / frame.reference["frequency"]) ** 2)
        mode_start = 0.5 * mass * frame.reference["mode_amplitude_0"] ** 2
        above = (frame.elastic_energy - start["elastic"]) + (frame.potential_energy - start["potential"])
        wave = frame.kinetic_energy() + above
        return {
            "mode_energy": mode,
            "mode_energy_error": mode / (mode_start * exact["mode_energy_ratio"]) - 1.0,
            "wave_energy": wave,
            "wave_energy_error": wave / (start["kinetic"] * exact["mechanical_energy_ratio"]) - 1.0,
        }


DIAGNOSTIC = WaveEnergy()
