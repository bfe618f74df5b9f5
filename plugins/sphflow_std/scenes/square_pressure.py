"""Initial pressure of the stretching square patch, by its Fourier series (PHYSICS.md 5.2).

p solves lap p = -2 rho A0^2 in the square |x|, |y| < L/2 with the stress-free values
p = +2 mu A0 on x = +-L/2 and p = -2 mu A0 on y = +-L/2:

    p = 2 rho A0^2 phi + 2 mu A0 [psi(x, y) - psi(y, x)]
    phi = (L^2/4 - x^2)/2 - sum_k b_k cosh(l_k y)/cosh(l_k L/2) cos(l_k x),  b_k = 4(-1)^k/(L l_k^3)
    psi = sum_k 4(-1)^k/((2k+1) pi) cos(l_k y) cosh(l_k x)/cosh(l_k L/2),    l_k = (2k+1) pi / L

Each point sums its own number of terms, until the next term's bound falls below 1e-16 of
the pressure scale: a point at distance d from an edge needs about 12 L / d terms.
"""
import math

import numpy as np
from numba import njit, prange

TOL = 1e-16
MAX_TERMS = 10_000_000


@njit(cache=True)
def _cosh_ratio(lam, s, half):
    """cosh(lam s) / cosh(lam half) for |s| <= half, without overflow."""
    a = abs(s)
    return math.exp(lam * (a - half)) * (1.0 + math.exp(-2.0 * lam * a)) / (1.0 + math.exp(-2.0 * lam * half))


@njit(cache=True)
def _phi(x, y, L):
    half = 0.5 * L
    total = 0.5 * (half * half - x * x)
    for k in range(MAX_TERMS):
        lam = (2 * k + 1) * math.pi / L
        bound = 4.0 / (L * lam**3) * _cosh_ratio(lam, y, half)
        if bound < TOL * L * L:
            break
        total -= (-1.0) ** k * bound * math.cos(lam * x)
    return total


@njit(cache=True)
def _psi(x, y, L):
    half = 0.5 * L
    total = 0.0
    for k in range(MAX_TERMS):
        lam = (2 * k + 1) * math.pi / L
        bound = 4.0 / ((2 * k + 1) * math.pi) * _cosh_ratio(lam, x, half)
        if bound < TOL:
            break
        total += (-1.0) ** k * bound * math.cos(lam * y)
    return total


@njit(parallel=True, cache=True)
def _pressure(x, y, L, rho, A0, mu, out):
    for i in prange(x.shape[0]):
        out[i] = 2.0 * rho * A0 * A0 * _phi(x[i], y[i], L) + 2.0 * mu * A0 * (_psi(x[i], y[i], L) - _psi(y[i], x[i], L))


def initial_pressure(x, y, L, rho, A0, mu):
    """p(x, y) at points strictly inside the square (on an edge the series converge slowly)."""
    x = np.ascontiguousarray(x, dtype=np.float64).ravel()
    y = np.ascontiguousarray(y, dtype=np.float64).ravel()
    out = np.empty_like(x)
    _pressure(x, y, float(L), float(rho), float(A0), float(mu), out)
    return out
