"""Linear theory of a small viscous standing gravity wave over a flat bottom (issue 14).

A mode η = a e^{st} cos kx on water of depth h, kinematic viscosity ν, gravity g, periodic
in x. Its mechanical energy (kinetic + gravitational potential relative to rest) decays as
e^{2 Re(s) t}, averaged over the oscillation. Three levels of the theory are given here.

Lamb (Hydrodynamics, 6th ed., art. 348) gives the deep-water energy rate 4νk² from the
dissipation of the irrotational motion, and art. 349 the exact deep-water relation
(s + 2νk²)² + gk = 4ν²k³m, m² = k² + s/ν.

Finite depth, free-slip bottom [derived here]: for φ ∝ cosh k(y+h) cos kx the dissipation
μ∮∂_n|∇φ|² dS is μ A² k³ sinh(2kh) λ cos²ωt per wavelength (nothing from the bottom, where φ_y
= φ_xy = 0), and the energy is ρ A² k sinh(2kh) λ/8. The rate is therefore 4νk² at every depth.

No-slip bottom [derived; the standard Stokes-layer result, e.g. Hunt 1952]: the bottom
layer, of thickness √(2ν/ω), under a slip velocity of amplitude A k |sin kx| dissipates
ρ U_b² √(νω/2)/2 per area, which adds 2k√(νω/2)/sinh(2kh) to the energy rate.

Exact (all orders in ν): ``mode()`` solves the linearised Navier-Stokes problem (potential plus
a vortical part decaying from each boundary) for s by a complex secant iteration that starts
from the first-order value. The first-order rate misses it by O(√(νk²/ω)) relative: 16% at
νk²/ω = 0.05, 1.6% at 5e-4 (deep water).

Energy history: the mode's real field Re[q e^{st}] has the energy e^{2 Re(s) t} (E0 + Re(E2 e^{2st'}))
with t' the imaginary part's phase, so it oscillates at twice the frequency about the envelope, by
about rate/(2ω) relative. ``energy_ratio(t)`` is E(t)/E(0) of the mode with η = 0 at t = 0 (the
phase of a wave released flat at its largest speed), from the null vector of the determinant;
its power balance dE/dt = −2μ∫D:D is checked on its own fields. ``mode_energy_ratio(t)`` is the
same mode's energy as an oscillator in the inviscid mode shape (what a particle run can measure
without its acoustic energy).
"""
from functools import cached_property

import numpy as np
from scipy import optimize

BOTTOMS = ("free_slip", "no_slip")


class StandingWave:
    """Frequency and energy decay of the wave mode of wavelength λ on depth h (SI units)."""

    def __init__(self, wavelength, depth, g, nu, bottom="free_slip"):
        if not (wavelength > 0 and depth > 0 and g > 0 and nu > 0):
            raise ValueError(f"standing wave needs wavelength, depth, g, nu > 0 (got {wavelength}, {depth}, {g}, {nu})")
        if bottom not in BOTTOMS:
            raise ValueError(f"bottom must be one of {BOTTOMS}, not {bottom!r}")
        self.k, self.h, self.g, self.nu, self.bottom = 2.0 * np.pi / wavelength, float(depth), float(g), float(nu), bottom
        self.omega0 = np.sqrt(self.g * self.k * np.tanh(self.k * self.h))  # inviscid frequency

    @property
    def lamb_energy_rate(self):
        """4νk²: the irrotational dissipation, at any depth over a free-slip bottom."""
        return 4.0 * self.nu * self.k**2

    @property
    def bottom_layer_energy_rate(self):
        """2k √(νω0/2)/sinh(2kh) of a no-slip bottom's Stokes layer, 0 over a free-slip one."""
        if self.bottom == "free_slip":
            return 0.0
        return 2.0 * self.k * np.sqrt(0.5 * self.nu * self.omega0) / np.sinh(2.0 * self.k * self.h)

    @property
    def first_order_energy_rate(self):
        """The energy decay rate to first order in the boundary layers."""
        return self.lamb_energy_rate + self.bottom_layer_energy_rate

    def _matrix(self, s):
        """The linearised free-surface problem at growth rate s, acting on (a1, a2, b_s, b_b, H).

        Unknowns (φ = (a1 cosh kY/cosh kh + a2 sinh kY/cosh kh) cos kx, ψ = (b_s e^{m(Y−h)} +
        b_b e^{−mY}) sin kx, η = H cos kx; Y = y + h, u = φ_x + ψ_y, v = φ_y − ψ_x, m² = k² + s/ν):
        two bottom conditions, then the kinematic, tangential-stress and normal-stress
        conditions at the surface. Each vortical part is O(1) at its own boundary, so the
        matrix stays scaled however thin the layers are.
        """
        k, h, g, nu = self.k, self.h, self.g, self.nu
        m = np.sqrt(k * k + s / nu + 0j)
        e = np.exp(-m * h)
        t, c0 = np.tanh(k * h), 1.0 / np.cosh(k * h)  # sinh, cosh of kh and 1 at Y = 0, over cosh kh
        if self.bottom == "no_slip":  # u = 0, v = 0 at Y = 0
            bottom = [[-k * c0, 0.0, m * e, -m, 0.0], [0.0, k * c0, -k * e, -k, 0.0]]
        else:  # v = 0, u_y = 0 at Y = 0
            bottom = [[0.0, k * c0, -k * e, -k, 0.0], [0.0, -k * k * c0, m * m * e, m * m, 0.0]]
        surface = [
            [-k * t, -k, k, k * e, s],  # s H = v(h)
            [-2 * k * k * t, -2 * k * k, m * m + k * k, (m * m + k * k) * e, 0.0],  # u_y + v_x = 0
            [s + 2 * nu * k * k, (s + 2 * nu * k * k) * t, -2 * nu * k * m, 2 * nu * k * m * e, g],  # p = ρgη + 2μv_y
        ]
        return np.array(bottom + surface, dtype=complex)

    def dispersion(self, s):
        """Determinant of the linearised free-surface problem at growth rate s (zero at a mode)."""
        return np.linalg.det(self._matrix(s))

    @cached_property
    def mode(self):
        """The exact complex growth rate s of the mode (Re s < 0, Im s its frequency)."""
        guess = -0.5 * self.first_order_energy_rate + 1j * self.omega0
        s = optimize.newton(self.dispersion, guess, x1=guess * (1 + 1e-3), tol=1e-14 * abs(guess), maxiter=100)
        if not (s.real < 0 and abs(s - guess) < 0.5 * abs(guess)):
            raise ArithmeticError(f"no viscous wave mode near {guess} (got {s}): the wave may be overdamped")
        return complex(s)

    @property
    def energy_decay_rate(self):
        """−2 Re s: the mechanical energy's envelope decays as e^{−rate t}."""
        return -2.0 * self.mode.real

    @property
    def frequency(self):
        """Im s, the damped angular frequency."""
        return self.mode.imag

    @cached_property
    def _profiles(self):
        """The mode's complex profiles on Gauss points: (Y, weights, U, V, U', V', H), with
        u = U(Y) sin kx, v = V(Y) cos kx, η = H cos kx, scaled so that η = 0 at t = 0."""
        k, h, s = self.k, self.h, self.mode
        m = np.sqrt(k * k + s / self.nu + 0j)
        a1, a2, bs, bb, H = np.linalg.svd(self._matrix(s))[2][-1].conj()  # null vector
        layer = min(20.0 / abs(m.real), h / 3)  # the vortical parts live within a few 1/Re(m)
        Y, w = _gauss([0.0, layer, h - layer, h], 64)
        ch, sh = np.cosh(k * Y) / np.cosh(k * h), np.sinh(k * Y) / np.cosh(k * h)
        es, eb = np.exp(m * (Y - h)), np.exp(-m * Y)
        phi, dphi, ddphi = a1 * ch + a2 * sh, k * (a1 * sh + a2 * ch), k * k * (a1 * ch + a2 * sh)
        psi, dpsi, ddpsi = bs * es + bb * eb, m * (bs * es - bb * eb), m * m * (bs * es + bb * eb)
        U, V = -k * phi + dpsi, dphi - k * psi
        dU, dV = -k * dphi + ddpsi, ddphi - k * dpsi
        c = 1j / H  # the phase with Re(c H) = 0: a flat surface at t = 0
        return Y, w, c * U, c * V, c * dU, c * dV, c * H

    def _quadratic(self, hermitian):
        """Per wavelength over ρλ/8: (∫|U|² + |V|² dY + g|H|², 2∫k²|U|² + |V'|² + |U' − kV|²/2 dY ν)
        or the same without the conjugates (the parts that oscillate at 2ω)."""
        Y, w, U, V, dU, dV, H = self._profiles
        q = (lambda z: np.abs(z) ** 2) if hermitian else (lambda z: z * z)
        energy = np.sum(w * (q(U) + q(V))) + self.g * q(H)
        dissipation = 4.0 * self.nu * np.sum(w * (self.k**2 * q(U) + q(dV) + 0.5 * q(dU - self.k * V)))
        return energy, dissipation

    def energy_ratio(self, t):
        """E(t)/E(0) of the mode released flat (η = 0 at t = 0), its 2ω oscillation included."""
        (e0, _), (e2, _) = self._quadratic(True), self._quadratic(False)
        t, s = np.asarray(t, dtype=float), self.mode
        return np.exp(2 * s.real * t) * (e0 + np.real(e2 * np.exp(2j * s.imag * t))) / (e0 + e2.real)

    def mode_energy_ratio(self, t):
        """(B² + (dB/dt)²/ω²)/B(0)² of the mode released flat, ω = Im s, where B is its velocity's
        projection on the inviscid shape (−cosh kY sin kx, sinh kY cos kx): the oscillator energy
        of the velocity and acceleration in that shape, which the ``wave_energy`` diagnostic
        measures on the particles."""
        Y, w, U, V, _, _, _ = self._profiles
        su, sv = -np.cosh(self.k * Y), np.sinh(self.k * Y)
        p, s = np.sum(w * (U * su + V * sv)) / np.sum(w * (su * su + sv * sv)), self.mode
        z = p * np.exp(s * np.asarray(t, dtype=float))
        return (np.real(z) ** 2 + (np.real(s * z) / s.imag) ** 2) / p.real**2

    def energy_envelope(self, t, energy0):
        """energy0 e^{−rate t}, the mode's mechanical energy averaged over its oscillation."""
        return energy0 * np.exp(-self.energy_decay_rate * np.asarray(t, dtype=float))


def _gauss(edges, n):
    """Gauss-Legendre points and weights, n on each interval between consecutive edges."""
    x, w = np.polynomial.legendre.leggauss(n)
    pts, wts = [], []
    for a, b in zip(edges[:-1], edges[1:]):
        pts.append(0.5 * (b - a) * x + 0.5 * (b + a))
        wts.append(0.5 * (b - a) * w)
    return np.concatenate(pts), np.concatenate(wts)
