"""Reference solution of the rotating circular patch (PHYSICS.md 4.3-4.4, candidate A).

The angular velocity ω = u_θ/r of the viscous disc obeys the radial heat equation in 4D,
∂ω/∂t = ν r⁻³ ∂_r(r³ ∂_r ω), with ∂_rω = 0 at r = 0 and at the free surface r = R. Its solution
is a Bessel series,

    ω(r, t) = ω_∞ + Σ_m c_m φ_m(r) exp(−ν k_m² t),   φ_m = 2 J1(k_m r)/(k_m r),   J2(k_m R) = 0,

with ω_∞ = 4 R⁻⁴ ∫ ω(r,0) r³ dr fixed by the conserved angular momentum. The φ_m are orthogonal
with weight r³ and ∫ φ_m² r³ dr = 2 R² J1(k_m R)² / k_m² (because J2(k_m R) = 0). The
coefficients use Green's identity with ω'(R, 0) = 0,

    c_m = −∫ (r³ ω')' φ_m dr / (2 R² J1(k_m R)²),

which is the same quadrature as ∫ ω φ_m r³ dr but without its cancellation: the direct form
loses all digits of c_m beyond m ≈ 1000 to round-off, this one keeps them to 1e-16.

Truncation: a time t keeps the modes with exp(−ν k_m² t) > 1e-14; since |c_m| < ω_∞ every
omitted term is below 1e-14 of ω_∞. That is 180 modes at t = 0.1 s, 57 at t = 1 s and 6 at
t = 100 s (ν = 1e-3). At t = 0 the series is no use: the cusp of ω (∝ r at r = 0, a kink of
the 4D-radial field) makes c_m ≈ −0.083 m⁻² ω0, so the terms at r = 0 fall below 1e-14 only after
≈ 3e6 modes and the sum there converges like 1/m (10 modes are 7e-3 off, 1000 modes 8e-5).
The integrals converge faster (E_k tail ∝ m⁻⁶, dE_k/dt tail ∝ m⁻⁴, ω(R) terms ∝ m⁻³·⁵), yet
dE_k/dt(0) to 1e-14 still needs ≈ 2000 modes. So ν t = 0 uses the closed form of ω(r, 0)
directly; 0 < t < 1e-3 s would need more than MAX_MODES modes and keeps MAX_MODES, so its
error near r = 0 grows to ≈ 4e-5 ω0 as t → 0 (the integrals stay converged to ≈ 1e-13).
"""
from functools import cached_property

import numpy as np
from scipy import special

TOL = 1e-14
MAX_MODES = 2000
GAUSS_MIN = 64  # Gauss-Legendre nodes for the closed form: its poles at ±i l give 1e-30 at 64


def _gauss(n, R):
    """n Gauss-Legendre nodes and weights on [0, R]."""
    x, w = np.polynomial.legendre.leggauss(n)
    return 0.5 * R * (x + 1.0), 0.5 * R * w


def _phi(x):
    """φ = 2 J1(x)/x, 1 at x = 0."""
    safe = np.where(x == 0.0, 1.0, x)
    return np.where(x == 0.0, 1.0, 2.0 * special.j1(safe) / safe)


def _dphi(x):
    """dφ/dx = −2 J2(x)/x, 0 at x = 0."""
    safe = np.where(x == 0.0, 1.0, x)
    return np.where(x == 0.0, 0.0, -2.0 * special.jv(2, safe) / safe)


class RotatingPatchReference:
    """Exact ω(r, t), energetics and initial pressure of the rotating patch (SI units).

    The methods broadcast r against t. Energies and rates are per metre of depth.
    """

    def __init__(self, R, l2, omega0, nu, rho0):
        self.R, self.l2, self.omega0, self.nu, self.rho0 = R, l2, omega0, nu, rho0
        self.mu = rho0 * nu
        self._slope = 2.0 * l2 * R / (l2 + R * R) ** 2  # dω/dr of the cusp term, per ω0

    # --- initial condition ------------------------------------------------------------------

    def omega_initial(self, r):
        """ω0 [l²/(l²+r²) + 2 l² R r/(l²+R²)²]: candidate A of PHYSICS.md 4.1."""
        r = np.asarray(r, dtype=float)
        return self.omega0 * (self.l2 / (self.l2 + r * r) + self._slope * r)

    def _domega_initial(self, r):
        return self.omega0 * (-2.0 * self.l2 * r / (self.l2 + r * r) ** 2 + self._slope)

    def _flux_divergence_initial(self, r):
        """(r³ ω')' of the initial condition, the integrand of the coefficients."""
        l4 = self.l2 * self.l2
        return self.omega0 * (-8.0 * l4 * r**3 / (self.l2 + r * r) ** 3 + 3.0 * self._slope * r * r)

    def pressure_initial(self, r, beta):
        """p(r, 0) of the radial balance ω² r = p_r/ρ0 + β² r with p(R) = 0 (PHYSICS.md 4.2)."""
        r = np.asarray(r, dtype=float)
        return self.rho0 * (0.5 * beta**2 * (self.R**2 - r * r) - (self._swsq(self.R) - self._swsq(r)))

    def _swsq(self, s):
        """Antiderivative of s ω(s, 0)², in closed form."""
        l2, b, l = self.l2, self._slope, np.sqrt(self.l2)
        return self.omega0**2 * (
            -0.5 * l2 * l2 / (l2 + s * s) + 2.0 * b * l2 * (s - l * np.arctan(s / l)) + 0.25 * b * b * s**4
        )

    # --- series -----------------------------------------------------------------------------

    @cached_property
    def omega_inf(self):
        r, w = _gauss(GAUSS_MIN, self.R)
        return 4.0 / self.R**4 * np.sum(self.omega_initial(r) * r**3 * w)

    @cached_property
    def _modes(self):
        """k_m and c_m of the first MAX_MODES modes."""
        k = special.jn_zeros(2, MAX_MODES) / self.R
        r, w = _gauss(MAX_MODES + GAUSS_MIN, self.R)
        source = self._flux_divergence_initial(r) * w
        c = np.array([-np.dot(source, _phi(km * r)) for km in k])
        return k, c / (2.0 * self.R**2 * special.j1(k * self.R) ** 2)

    def _n_modes(self, tau):
        """Modes whose factor exp(−k² τ) exceeds TOL at the smallest positive τ = ν t."""
        positive = tau[tau > 0.0]
        if positive.size == 0:
            return 0
        k_max = np.sqrt(np.log(1.0 / TOL) / positive.min())
        return int(np.searchsorted(self._modes[0], k_max))

    def _field(self, r, t):
        """ω and ∂_rω at (r, t), broadcast; the closed form where ν t = 0."""
        r, tau = np.asarray(r, dtype=float), self.nu * np.asarray(t, dtype=float)
        n = self._n_modes(tau)
        k, c = self._modes if n else ((), ())
        series, series_r = self.omega_inf, 0.0
        for km, cm in zip(k[:n], c[:n]):
            amp = cm * np.exp(-km * km * tau)
            series = series + amp * _phi(km * r)
            series_r = series_r + amp * km * _dphi(km * r)
        live = tau > 0.0
        return np.where(live, series, self.omega_initial(r)), np.where(live, series_r, self._domega_initial(r))

    def omega(self, r, t):
        return self._field(r, t)[0]

    # --- integrals --------------------------------------------------------------------------

    def _integral(self, t, integrand):
        """∫_0^R integrand(ω, ω_r) r³ dr at each t, with nodes that resolve the modes in use."""
        t = np.asarray(t, dtype=float)
        r, w = _gauss(2 * self._n_modes(self.nu * t) + GAUSS_MIN, self.R)
        omega, omega_r = self._field(r, t[..., None])
        return np.sum(integrand(omega, omega_r) * r**3 * w, axis=-1)

    def kinetic_energy(self, t):
        """E_k = π ρ0 ∫ ω² r³ dr."""
        return np.pi * self.rho0 * self._integral(t, lambda om, om_r: om * om)

    def dEk_dt(self, t):
        """Exact dE_k/dt = −∫ 2μ D:D dA = −2πμ ∫ r³ ω_r² dr."""
        return -2.0 * np.pi * self.mu * self._integral(t, lambda om, om_r: om_r * om_r)

    def morris_rate(self, t):
        """−μ ∫ |∇u|² dA, the Morris operator's limit: exact − 2πμ R² ω(R, t)² (PHYSICS.md 4.4)."""
        return self.dEk_dt(t) - 2.0 * np.pi * self.mu * self.R**2 * self.omega(self.R, t) ** 2

    def angular_momentum(self, t):
        """2π ρ0 ∫ ω r³ dr = π ρ0 ω_∞ R⁴/2 at every t (the series' modes carry none)."""
        return 2.0 * np.pi * self.rho0 * self._integral(t, lambda om, om_r: om)
