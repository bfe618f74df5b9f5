"""Kick-drift-kick leapfrog with a predicted velocity: second order, one right-hand side a step.

    v* = v + dt/2 a(n), rho* = rho + dt/2 D(n)           (kick)
    x(n+1) = x + dt v*                                   (drift)
    a(n+1), D(n+1) at x(n+1), v* + dt/2 a(n), rho* + dt/2 D(n)   (predicted end state)
    v(n+1) = v* + dt/2 a(n+1), rho(n+1) = rho* + dt/2 D(n+1)   (kick)

The slopes of the end of a step start the next one (first same as last), so they are the
integrator's state: checkpointed, and reordered with the particles. The viscous and continuity
terms depend on v, so the end state's slopes are taken at the predicted velocity; the error that
makes is O(dt^2) in the slope, O(dt^3) per step, so the scheme stays second order (checked by
the conformance kit).

Its acoustic limit is RK4's, its viscous one is not. On the damping dv/dt = -lambda v, with
z = lambda dt and w = dt a, one step maps (v, w) by [[1 - z/2, (1 - z)/2], [-z, -z]]: trace
1 - 3z/2, determinant -z/2, stable for z < 1 only, against 2.785 for RK4. So its viscous number
is RK4's 0.125 scaled by 1/2.785, the same margin inside its own region: 0.045. (At L/dx = 320
on the stretching square, where the viscous limit sets dt, 0.125 diverged within 69 steps.)
"""
import numpy as np

from sphflow.plugin import Options


class KickDriftKick:
    name = "kick_drift_kick"
    stages = 1
    order = 2
    viscous_number = 0.045  # 0.125 / 2.785: see the module docstring
    options = Options

    def __init__(self, n: int, dim: int, opts=None):
        self.acc, self.drho = np.zeros((n, dim)), np.zeros(n)
        self.v_half, self.rho_half = np.zeros((n, dim)), np.zeros(n)
        self.valid = np.zeros(1, np.int8)  # the slopes hold those of the current state

    def state(self):
        return {"acc": self.acc, "drho": self.drho, "valid": self.valid}

    def load_state(self, arrays):
        self.acc[:], self.drho[:], self.valid[:] = arrays["acc"], arrays["drho"], arrays["valid"]

    def reset(self):
        """The state was changed between steps (particle shifting): the next step starts from
        fresh slopes, at one more right-hand side."""
        self.valid[0] = 0

    def permute(self, order):
        self.acc[:] = self.acc[order]
        self.drho[:] = self.drho[order]

    def start_slopes(self, t, x, v, rho, rhs):
        """The slopes of the state at the start of a step in ``acc``, ``drho``: those the last
        step ended with, or one fresh right-hand side."""
        if not self.valid[0]:
            acc, drho = rhs(t, x, v, rho)
            self.acc[:], self.drho[:] = acc, drho
            self.valid[0] = 1

    def step(self, t, dt, x, v, rho, rhs):
        self.start_slopes(t, x, v, rho, rhs)
        half = 0.5 * dt
        np.multiply(self.acc, half, out=self.v_half)
        self.v_half += v
        np.multiply(self.drho, half, out=self.rho_half)
        self.rho_half += rho
        x += dt * self.v_half
        np.multiply(self.acc, half, out=v)
        v += self.v_half
        np.multiply(self.drho, half, out=rho)
        rho += self.rho_half
        acc, drho = rhs(t + dt, x, v, rho)
        self.acc[:], self.drho[:] = acc, drho
        self.valid[0] = 1
        np.multiply(self.acc, half, out=v)
        v += self.v_half
        np.multiply(self.drho, half, out=rho)
        rho += self.rho_half
