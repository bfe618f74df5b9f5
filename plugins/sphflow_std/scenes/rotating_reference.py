"""Reference solution of the rotating circular patch (PHYSICS.md 4.3-4.4, candidate A).

The angular velocity ω = u_θ/r of the viscous disc obeys the radial heat equation in 4D,
∂ω/∂t = ν r⁻³ ∂_r(r³ ∂_r ω), with ∂_rω = 0 at r = 0 and at the free surface r = R. Its solution
is a Bessel series,

    ω(r, t) = ω_∞ + Σ_m c_m φ_m(r) exp(−ν k_m² t),   φ_m = 2 J1(k_m r)/(k_m r),   J2(k_m R) = 0,

with ω_∞ = 4 R⁻⁴ ∫ ω(r,0) r³ dr fixed by the conserved angular momentum. The φ_m are orthogonal
with weight r³ and ∫ φ_m² r³ dr = 2 R² J1(k_m R)² / k_m² (because J2(k_m R) = 0). The
coefficients use Green's identity with ω'(R, 0) = 0,

    c_m = −∫ (r³ ω')' φ_m dr / (2 R² J1(k_m R)²),

which is the same quadrature as ∫ ω φ_m r³ dr but without its cancellation (the direct form
loses ~1e-10 of c_m beyond m ≈ 100, 3% of c_2000; this one agrees with itself on twice the
nodes to 2e-16).

Truncation: a time t keeps the modes with exp(−ν k_m² t) > 1e-14; since |c_m| ≤ c_1 every
omitted term is below 1e-14 of the largest. With ν = 1e-3 m²/s that is 1806 modes at t = 1e-3 s,
179 at 0.1 s, 56 at 1 s and 4 at 100 s.

At t = 0 the series is no use: the cusp of ω (∝ r at r = 0, a kink of the 4D-radial field)
makes c_m → −0.0786 ω0 m⁻², so the terms at r = 0 fall below 1e-14 of c_1 only after ≈ 5e6
modes and the sum there converges like 1/m (1000 modes are 8e-5 off). The integrals converge faster:
E_k to 1e-14 with ≈ 70 modes (tail ∝ m⁻⁶), dE_k/dt with ≈ 1200 (tail ∝ m⁻⁴), ω(R) with
≈ 7000 (terms ∝ m⁻³·⁵; extrapolated). So ν t = 0 uses the closed form of ω(r, 0), and
0 < t < 8e-4 s keeps MAX_MODES modes, whose error near r = 0 grows to ≈ 4e-5 ω0 as t → 0
while the integrals stay within 1e-14.
"""
from functools import cached_property, lru_cache

import numpy as np
from scipy import special

TOL = 1e-14
MAX_MODES = 2000
GAUSS_MIN = 64  # Gauss-Legendre nodes for the closed form: its poles at ±i l give 1e-30 at 64;
# M modes take M + GAUSS_MIN nodes, enough for c_m and for products of modes damped to 1e-14


def _legendre_p(n, x):
    """P_n(x) and P_n'(x) by the three-term recurrence."""
    p0, p1 = np.ones_like(x), x
    for k in range(2, n + 1):
        p0, p1 = p1, ((2 * k - 1) * x * p1 - (k - 1) * p0) / k
    return p1, n * (p0 - x * p1) / ((1.0 - x) * (1.0 + x))


@lru_cache(maxsize=16)
def _legendre(n):
    """Gauss-Legendre rule on [-1, 1]: scipy's O(n) nodes polished by one Newton step.

    scipy's own weights are ~1e-13 off (numpy's leggauss is exact but O(n³), 15 s at n = 2000).
    """
    x = special.roots_legendre(n)[0]
    p, dp = _legendre_p(n, x)
    x = x - p / dp
    dp = _legendre_p(n, x)[1]
    return x, 2.0 / ((1.0 - x) * (1.0 + x) * dp * dp)


def _gauss(n, R):
    """n Gauss-Legendre nodes and weights on [0, R]."""
    x, w = _legendre(n)
    return 0.5 * R * (x + 1.0), 0.5 * R * w


def _phi(k, r):
    """φ = 2 J1(kr)/(kr), 1 at r = 0."""
    x = k * r
    safe = np.where(x == 0.0, 1.0, x)
    return np.where(x == 0.0, 1.0, 2.0 * special.j1(safe) / safe)


def _phi_r(k, r):
    """dφ/dr = −2k J2(kr)/(kr), 0 at r = 0."""
    x = k * r
    safe = np.where(x == 0.0, 1.0, x)
    return np.where(x == 0.0, 0.0, -2.0 * k * special.jv(2, safe) / safe)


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
        """ω'(r, 0), zero at r = R."""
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
    def modes(self):
        """(k_m, c_m) of the first MAX_MODES modes."""
        k = special.jn_zeros(2, MAX_MODES) / self.R
        r, w = _gauss(MAX_MODES + GAUSS_MIN, self.R)
        source = self._flux_divergence_initial(r) * w
        c = np.array([-np.dot(source, _phi(km, r)) for km in k])
        return k, c / (2.0 * self.R**2 * special.j1(k * self.R) ** 2)

    def _n_modes(self, tau):
        """Modes whose factor exp(−k² τ) exceeds TOL at the smallest positive τ = ν t."""
        positive = tau[tau > 0.0]
        if positive.size == 0:
            return 0
        k_max = np.sqrt(np.log(1.0 / TOL) / positive.min())
        return int(np.searchsorted(self.modes[0], k_max))

    def _series(self, r, t, closed, mean, basis):
        """mean + Σ c_m exp(−ν k_m² t) basis(k_m, r) where ν t > 0, closed(r) where ν t = 0."""
        r, tau = np.asarray(r, dtype=float), self.nu * np.asarray(t, dtype=float)
        n = self._n_modes(tau)
        k, c = self.modes if n else ((), ())
        total = mean
        for km, cm in zip(k[:n], c[:n]):
            total = total + cm * np.exp(-km * km * tau) * basis(km, r)
        return np.where(tau > 0.0, total, closed(r))

    def omega(self, r, t):
        """ω(r, t): the series, or the closed form where ν t = 0."""
        return self._series(r, t, self.omega_initial, self.omega_inf, _phi)

    def _omega_r(self, r, t):
        """∂_rω(r, t), zero at r = 0 and R."""
        return self._series(r, t, self._domega_initial, 0.0, _phi_r)

    # --- integrals --------------------------------------------------------------------------

    def _integral(self, t, field, power):
        """∫_0^R field(r, t)^power r³ dr at each t, on nodes that resolve the modes in use."""
        t = np.asarray(t, dtype=float)
        r, w = _gauss(self._n_modes(self.nu * t) + GAUSS_MIN, self.R)
        return np.sum(field(r, t[..., None]) ** power * r**3 * w, axis=-1)

    def kinetic_energy(self, t):
        """E_k = π ρ0 ∫ ω² r³ dr."""
        return np.pi * self.rho0 * self._integral(t, self.omega, 2)

    def dEk_dt(self, t):
        """Exact dE_k/dt = −∫ 2μ D:D dA = −2πμ ∫ r³ ω_r² dr."""
        return -2.0 * np.pi * self.mu * self._integral(t, self._omega_r, 2)

    def morris_rate(self, t):
        """−μ ∫ |∇u|² dA, the Morris operator's limit: exact − 2πμ R² ω(R, t)² (PHYSICS.md 4.4)."""
        return self.dEk_dt(t) - 2.0 * np.pi * self.mu * self.R**2 * self.omega(self.R, t) ** 2

    def angular_momentum(self, t):
        """2π ρ0 ∫ ω r³ dr = π ρ0 ω_∞ R⁴/2 at every t (the series' modes carry none)."""
        return 2.0 * np.pi * self.rho0 * self._integral(t, self.omega, 1)
