"""Every registered kernel: unit integral, compact support, derivatives, in each dimension."""
import math

import numpy as np
import pytest
from scipy.integrate import quad

from sphflow.model import registry

SPHERE = {1: 2.0, 2: 2.0 * math.pi, 3: 4.0 * math.pi}  # measure of the unit sphere S^(n-1)
CASES = [(name, dim) for name in registry.names("kernel") for dim in registry.get("kernel", name).dims]


def radial_integral(f, kernel, dim):
    points = [q for q in range(1, int(kernel.support)) if q < kernel.support]
    return SPHERE[dim] * quad(lambda q: f(q) * q ** (dim - 1), 0.0, kernel.support, points=points,
                              epsabs=1e-14, epsrel=1e-13, limit=200)[0]


@pytest.mark.parametrize("name,dim", CASES)
def test_integrates_to_one(name, dim):
    k = registry.get("kernel", name)
    assert radial_integral(lambda q: k.w(q, dim), k, dim) == pytest.approx(1.0, abs=1e-10)


@pytest.mark.parametrize("name,dim", CASES)
def test_first_moment_of_gradient(name, dim):
    """int s W'(s) dV = -n: the identity behind every interior limit (needs W(support) = 0)."""
    k = registry.get("kernel", name)
    assert radial_integral(lambda q: q * k.dw(q, dim), k, dim) == pytest.approx(-dim, abs=1e-9)


@pytest.mark.parametrize("name,dim", CASES)
def test_compact_support(name, dim):
    k = registry.get("kernel", name)
    for q in (k.support, k.support + 1e-12, 1.5 * k.support, 10.0):
        assert k.w(q, dim) == 0.0 and k.dw(q, dim) == 0.0 and k.d2w(q, dim) == 0.0
    inside = np.linspace(0.0, k.support * (1 - 1e-6), 400)
    values = np.array([k.w(q, dim) for q in inside])
    if k.positive:
        assert (values > 0).all()
    assert k.w(0.0, dim) == values.max()


@pytest.mark.parametrize("name,dim", CASES)
def test_derivatives_match_finite_differences(name, dim):
    """Central differences, step 1e-5: truncation error ~1e-10 times the third derivative."""
    k = registry.get("kernel", name)
    step = 1e-5
    qs = np.linspace(0.01, k.support - 0.01, 97)
    qs = qs[np.abs(qs - np.round(qs)) > 2 * step]  # off the knots of piecewise kernels
    scale1 = max(abs(k.dw(q, dim)) for q in qs)
    scale2 = max(abs(k.d2w(q, dim)) for q in qs)
    for q in qs:
        fd1 = (k.w(q + step, dim) - k.w(q - step, dim)) / (2 * step)
        fd2 = (k.dw(q + step, dim) - k.dw(q - step, dim)) / (2 * step)
        assert abs(k.dw(q, dim) - fd1) < 1e-8 * scale1, q
        assert abs(k.d2w(q, dim) - fd2) < 1e-8 * scale2, q


def test_gaussian_constants_match_physics_md():
    """PHYSICS.md 3.1: C_1, C_2, C_3 of the renormalised Gaussian."""
    k = registry.get("kernel", "gaussian")
    e9 = math.exp(-9.0)
    for dim, c in ((1, 0.564437851), (2, 0.318703197), (3, 0.180117822)):
        assert k.w(0.0, dim) == pytest.approx(c * (1 - e9), rel=1e-8)


@pytest.mark.parametrize("name,dim", CASES)
def test_gradient_factor_is_dw_over_q(name, dim):
    """dwq(q^2) = (dw/dq)/q: the pair loop's form of the gradient, free of the square root."""
    k = registry.get("kernel", name)
    for q in np.linspace(1e-3, k.support * 1.2, 301):
        assert k.dwq(q * q, dim) == pytest.approx(k.dw(q, dim) / q, rel=1e-12, abs=1e-300)
