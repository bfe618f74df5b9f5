"""The decay rate of a damped oscillation recorded over time (a standing wave's mode amplitude).

B(t) = B0 exp(-rate t / 2) cos(omega t + phase) + c is fitted by least squares, started from the
frequency the caller expects; ``rate`` is then the decay rate of the oscillation's energy (B^2).
An energy recorded over time, E0 exp(-rate t) (1 + alpha cos 2wt + beta sin 2wt) (a damped
mode's, with its oscillation at twice the frequency), is fitted by ``fit_energy_decay``.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import optimize


@dataclass(frozen=True)
class Decay:
    rate: float  # energy decay rate [1/s]
    omega: float  # angular frequency [1/s]
    amplitude: float
    residual: float  # RMS misfit over the amplitude


def fit_decay(t, b, omega: float, start: float = 0.0) -> Decay:
    """Fit B0 exp(-rate t / 2) cos(omega t + phase) + c to b(t) for t >= start."""
    t, b = np.asarray(t, float), np.asarray(b, float)
    keep = (t >= start) & np.isfinite(b)
    t, b = t[keep], b[keep]

    def model(tt, b0, rate, w, phase, c):
        return b0 * np.exp(-0.5 * rate * tt) * np.cos(w * tt + phase) + c

    guess = (np.abs(b).max(), 0.0, omega, 0.0, 0.0)
    p, _ = optimize.curve_fit(model, t, b, p0=guess, maxfev=20000)
    b0, rate, w, _, _ = p
    misfit = float(np.sqrt(np.mean((model(t, *p) - b) ** 2)) / abs(b0))
    return Decay(rate=float(rate), omega=float(abs(w)), amplitude=float(abs(b0)), residual=misfit)


def fit_energy_decay(t, e, omega: float, start: float = 0.0) -> float:
    """The rate of E0 exp(-rate t) (1 + alpha cos 2 omega t + beta sin 2 omega t) fitted to e(t), t >= start."""
    t, e = np.asarray(t, float), np.asarray(e, float)
    keep = (t >= start) & np.isfinite(e)
    t, e = t[keep], e[keep]

    def model(tt, e0, rate, a, b):
        return e0 * np.exp(-rate * tt) * (1 + a * np.cos(2 * omega * tt) + b * np.sin(2 * omega * tt))

    p, _ = optimize.curve_fit(model, t, e, p0=(e[0], 0.0, 0.0, 0.0), maxfev=20000)
    return float(p[1])
