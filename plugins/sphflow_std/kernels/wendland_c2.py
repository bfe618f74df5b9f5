"""Wendland C2 kernel, support 2h (Wendland 1995; Dehnen & Aly 2012).

2D/3D: alpha_n (1 - q/2)^4 (2q + 1); 1D uses its own C2 polynomial (5/8)(1 - q/2)^3 (1.5q + 1).
For the Gaussian's 4dx cut-off use h = 2dx.
"""
import math

from numba import njit

from sphflow.plugin import Kernel

SIGMA = (0.0, 5.0 / 8.0, 7.0 / (4.0 * math.pi), 21.0 / (16.0 * math.pi))


@njit(cache=True)
def w(q, dim):
    if q >= 2.0:
        return 0.0
    a = 1.0 - 0.5 * q
    if dim == 1:
        return SIGMA[1] * a * a * a * (1.5 * q + 1.0)
    return SIGMA[dim] * a * a * a * a * (2.0 * q + 1.0)


@njit(cache=True)
def dw(q, dim):
    if q >= 2.0:
        return 0.0
    a = 1.0 - 0.5 * q
    if dim == 1:
        return -3.0 * SIGMA[1] * q * a * a
    return -5.0 * SIGMA[dim] * q * a * a * a


@njit(cache=True)
def d2w(q, dim):
    if q >= 2.0:
        return 0.0
    a = 1.0 - 0.5 * q
    if dim == 1:
        return -3.0 * SIGMA[1] * a * (1.0 - 1.5 * q)
    return -5.0 * SIGMA[dim] * a * a * (1.0 - 2.0 * q)


@njit(cache=True)
def dwq(q2, dim):
    if q2 >= 4.0:
        return 0.0
    a = 1.0 - 0.5 * math.sqrt(q2)
    if dim == 1:
        return -3.0 * SIGMA[1] * a * a
    return -5.0 * SIGMA[dim] * a * a * a


KERNEL = Kernel(
    name="wendland_c2",
    support=2.0,
    w=w,
    dw=dw,
    d2w=d2w,
    dwq=dwq,
    default_h_over_dx=2.0,
    reference="Wendland, Adv. Comput. Math. 4 (1995) 389; PHYSICS.md 3.2",
)
