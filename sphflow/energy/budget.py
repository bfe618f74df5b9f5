"""The energy budget of one run: where the joules of E_k + E_el went between its first and last frame.

The ``energy_rates`` diagnostic records at every frame the terms into which the scheme splits
d(E_k + E_el)/dt exactly (fluid-fluid pressure power and elastic rate cancel pair by pair; what
is left is viscous dissipation, the walls' work, density diffusion and the body forces) and
their integrals over every step of the run (sphflow/energy/rate_integrals.py: as accurate as the
integrator). These are set against the change of the energies read at the first and last
frame; the residual is what the time integration leaves unaccounted. Beside them the table
gives each term's trapezoid over the frames alone with Richardson's estimate of its error,
(T_h - T_2h) / 3 from the same rule over every other frame: it shows how far apart the frames
may be for a rate that swings with the acoustic period or jumps at an impulsive start. A body
force with a potential also closes the potential energy: dE_pot/dt = -body power.
Particle shifting changes E_k + E_el (its velocity and density corrections) and E_pot (its moved
positions) between steps: those changes are summed exactly where they happen, so their line has
no trapezoid error; a run that did not shift (or a dataset that predates them) has no such line.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import xarray as xr
from rich.table import Table

from ..errors import CaseError

TERMS = (
    ("viscous dissipation, fluid pairs", "viscous_power_fluid"),
    ("wall work, viscous pairs", "wall_viscous_power"),
    ("wall work, pressure pairs", "wall_pressure_power"),
    ("wall work, continuity pairs (elastic)", "wall_elastic_rate"),
    ("density diffusion (elastic)", "diffusion_elastic_rate"),
    ("body forces", "body_power"),
)
SHIFTING = ("particle shifting (jumps between steps)", "shifting_work_integral")
SHIFTING_POTENTIAL = "shifting_potential_integral"
ENERGIES = ("kinetic_energy", "elastic_energy", "potential_energy")
NEEDED = ENERGIES + tuple(name for _, name in TERMS) + tuple(f"{name}_integral" for _, name in TERMS) + (
    "rate_identity_residual",)


@dataclass
class Line:
    label: str
    value: float  # J (per unit of the missing depth): over the steps, or the change of an energy
    trapezoid: float = math.nan  # the same over the frames alone
    quadrature: float = math.nan  # Richardson's estimate of the trapezoid's error (NaN: too few frames)


@dataclass
class Budget:
    t0: float
    t_end: float
    frames: int
    units: str
    changes: list[Line]  # E_k, E_el, E_pot from the first to the last frame (exact: no quadrature)
    terms: list[Line]  # the integrals of the rates
    identity: float  # largest |rate_identity_residual| over the frames (W: round-off)

    def _value(self, label: str) -> float:
        return next(line.value for line in self.changes if line.label == label)

    @property
    def residual(self) -> float:
        """Delta E_k + Delta E_el less the integrated rates: the joules not accounted for."""
        return self._value("E_k") + self._value("E_el") - sum(line.value for line in self.terms)

    @property
    def frames_residual(self) -> float:
        """The residual with the trapezoid over the frames in place of the step integrals."""
        return self._value("E_k") + self._value("E_el") - sum(line.trapezoid for line in self.terms)

    @property
    def quadrature(self) -> float:
        """Richardson's estimate of the trapezoid's error in the sum of the terms."""
        return sum(line.quadrature for line in self.terms)

    shifted_potential: float = 0.0  # what the shifts changed of E_pot

    @property
    def potential_residual(self) -> float:
        """Delta E_pot + integral of the body power less the shifts' change of it (NaN without a
        potential)."""
        body = next(line.value for line in self.terms if line.label == "body forces")
        return self._value("E_pot") + body - self.shifted_potential

    @property
    def scale(self) -> float:
        """The largest flow of the budget: the largest |change| of an energy or |term|."""
        return max(abs(line.value) for line in self.changes + self.terms if math.isfinite(line.value))


def integrate(t: np.ndarray, y: np.ndarray) -> tuple[float, float]:
    """(trapezoid integral, Richardson estimate of its error) of y(t) sampled at the frames."""
    total = float(np.trapezoid(y, t))
    m = len(t) if len(t) % 2 else len(t) - 1  # an even number of intervals for the coarse rule
    if m < 3:
        return total, math.nan
    fine, coarse = np.trapezoid(y[:m], t[:m]), np.trapezoid(y[:m:2], t[:m:2])
    return total, float(fine - coarse) / 3.0


def budget(ds: xr.Dataset) -> Budget:
    """The budget of one run dataset; CaseError if it did not record the energies and rates."""
    missing = [name for name in NEEDED if name not in ds]
    if missing:
        raise CaseError("the run did not record " + ", ".join(missing) + ": add energy, energy_budget and "
                        "energy_rates to output.diagnostics")
    ok = np.isfinite(ds["kinetic_energy"].values)
    if ok.sum() < 2:
        raise CaseError("the run has fewer than two frames: no budget to close")
    sub = ds.isel(time=np.flatnonzero(ok))
    t = sub["time"].values.astype(float)
    def change(name):
        return float(sub[name].values[-1] - sub[name].values[0])

    changes = [Line(label, change(name)) for label, name in zip(("E_k", "E_el", "E_pot"), ENERGIES)]
    terms = [Line(label, change(f"{name}_integral"), *integrate(t, sub[name].values)) for label, name in TERMS]
    if SHIFTING[1] in sub and np.any(sub[SHIFTING[1]].values != 0.0):
        terms.append(Line(SHIFTING[0], change(SHIFTING[1]), change(SHIFTING[1]), 0.0))
    shifted_potential = change(SHIFTING_POTENTIAL) if SHIFTING_POTENTIAL in sub else 0.0
    return Budget(t0=float(t[0]), t_end=float(t[-1]), frames=len(t), units=ds["kinetic_energy"].attrs.get("units", ""),
                  changes=changes, terms=terms, identity=float(np.nanmax(np.abs(sub["rate_identity_residual"].values))),
                  shifted_potential=shifted_potential)


def rows(b: Budget) -> list[list[str]]:
    """[what, joules, share of the largest flow, trapezoid over the frames, its error estimate]."""
    share = (lambda x: f"{x / b.scale:+.2e}") if b.scale > 0 else (lambda x: "-")
    out = [[f"change of {line.label}", f"{line.value:+.6e}", share(line.value), "", ""] for line in b.changes]
    out += [[f"integral of {line.label}", f"{line.value:+.6e}", share(line.value), f"{line.trapezoid:+.6e}",
             f"{line.quadrature:+.1e}"] for line in b.terms]
    out.append(["residual: change of E_k + E_el less the integrals", f"{b.residual:+.3e}", share(b.residual),
                f"{b.frames_residual:+.3e}", f"{b.quadrature:+.1e}"])
    out.append(["change of E_pot + integral of body forces" + (" less shifting's" if b.shifted_potential else ""),
                f"{b.potential_residual:+.3e}",
                share(b.potential_residual), "", ""])
    return out


COLUMNS = ("", "joules (over the steps)", "share of the largest flow", "trapezoid over the frames",
           "its error estimate")


def caption(b: Budget) -> str:
    return (f"t = {b.t0:g} to {b.t_end:g} s over {b.frames} frames; joules in {b.units}; largest flow "
            f"{b.scale:.4e}; the rates' identity at the frames holds to {b.identity:.1e} W")


def table(b: Budget, title: str) -> Table:
    out = Table(*COLUMNS, title=title, caption=caption(b))
    for row in rows(b):
        out.add_row(*row)
    return out


def markdown(b: Budget, title: str) -> str:
    lines = [f"### {title}", "", "| " + " | ".join(COLUMNS) + " |", "|" + "---|" * len(COLUMNS)]
    lines += ["| " + " | ".join(row) + " |" for row in rows(b)]
    return "\n".join(lines + ["", caption(b), ""])
