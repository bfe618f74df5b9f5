"""Cubic B-spline kernel, support 2h (Monaghan & Lattanzio 1985; Monaghan 1992)."""
import math

from numba import njit

from sphflow.plugin import Kernel

SIGMA = (0.0, 2.0 / 3.0, 10.0 / (7.0 * math.pi), 1.0 / math.pi)


@njit(cache=True)
def w(q, dim):
    if q >= 2.0:
        return 0.0
    if q < 1.0:
        return SIGMA[dim] * (1.0 - 1.5 * q * q + 0.75 * q * q * q)
    b = 2.0 - q
    return SIGMA[dim] * 0.25 * b * b * b


@njit(cache=True)
def dw(q, dim):
    if q >= 2.0:
        return 0.0
    if q < 1.0:
        return SIGMA[dim] * (-3.0 * q + 2.25 * q * q)
    b = 2.0 - q
    return -0.75 * SIGMA[dim] * b * b


@njit(cache=True)
def d2w(q, dim):
    if q >= 2.0:
        return 0.0
    if q < 1.0:
        return SIGMA[dim] * (-3.0 + 4.5 * q)
    return 1.5 * SIGMA[dim] * (2.0 - q)


@njit(cache=True)
def dwq(q2, dim):
    if q2 >= 4.0:
        return 0.0
    q = math.sqrt(q2)
    if q < 1.0:
        return SIGMA[dim] * (-3.0 + 2.25 * q)
    b = 2.0 - q
    return -0.75 * SIGMA[dim] * b * b / q


KERNEL = Kernel(
    name="cubic_spline",
    support=2.0,
    w=w,
    dw=dw,
    d2w=d2w,
    dwq=dwq,
    default_h_over_dx=1.3,
    reference="Monaghan, Annu. Rev. Astron. Astrophys. 30 (1992) 543; PHYSICS.md 3.3",
)
