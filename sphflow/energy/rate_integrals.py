"""The energy budget's rates integrated over every step of a run, not over the frames.

Frames are too far apart to integrate a rate that swings with the acoustic period or jumps at
an impulsive start. Every right-hand side the integrator asks for is sampled (its time and
the rates of plugin.budget_rates at the state it was given), and each step integrates its own
samples, plus the last one before it where that lies at the step's start (a frame's, or the
previous step's), by the interpolatory rule on their distinct times. For RK4 (stages at 0,
1/2, 1/2, 1) that is Simpson's rule with RK4's own weights 1/6, 1/3, 1/3, 1/6, so the
integrals are as accurate as the integrator; for kick-drift-kick (one evaluation at the end of
the step) it is the trapezoid over the step.

Particle shifting changes the state between steps, outside any right-hand side: its changes of
E_k + E_el (``shifting_work``: the velocity and density corrections) and of E_pot
(``shifting_potential``: the moved positions) are jumps, added at the steps where they happen
after the integrated rates (``jump``).
"""
from __future__ import annotations

import numpy as np


def weights(nodes: np.ndarray) -> np.ndarray:
    """Weights on [0, 1] of the interpolatory rule through the distinct ``nodes``."""
    powers = np.arange(len(nodes))
    return np.linalg.solve(nodes[None, :] ** powers[:, None], 1.0 / (powers + 1.0))


SHIFTING_TERMS = ("shifting_work", "shifting_potential")  # jumps, in ``total`` after the rates


class RateIntegrals:
    def __init__(self, n_terms: int, n_jumps: int = 0):
        self.n_terms = n_terms
        self.total = np.zeros(n_terms + n_jumps)  # from t = 0: the rates' integrals, then the jumps' sums
        self._samples: list[tuple[float, np.ndarray]] = []
        self._last: tuple[float, np.ndarray] | None = None

    def sample(self, t: float, rates: np.ndarray) -> None:
        self._samples.append((t, rates))

    def step(self, t0: float, t1: float) -> None:
        """Add the integral over the step [t0, t1] from its samples; start the next step."""
        samples = self._samples
        if self._last is not None and self._last[0] == t0 and all(t != t0 for t, _ in samples):
            samples = [self._last] + samples
        if samples:
            c = np.round([(t - t0) / (t1 - t0) for t, _ in samples], 12)
            nodes, which = np.unique(c, return_inverse=True)
            w = weights(nodes)[which] / np.bincount(which)[which]  # a node's weight shared by its samples
            self.total[: self.n_terms] += (t1 - t0) * np.einsum("s,sk->k", w, np.array([r for _, r in samples]))
            self._last = samples[-1]
        self._samples = []

    def jump(self, amounts: np.ndarray) -> None:
        """Add a change of the state between steps (one amount per jump term)."""
        self.total[self.n_terms:] += amounts

    def restore(self, saved: np.ndarray) -> None:
        """Go on from a checkpoint's totals; one written before the jump terms existed has none
        (zeros: it was not shifted, or its shifts were not counted)."""
        self.total[:] = 0.0
        self.total[: len(saved)] = saved
