"""Wendland C4 kernel, support 2h (Wendland 1995; Dehnen & Aly, MNRAS 425, 2012), 2D and 3D.

sigma_n (1 - q/2)^6 (1 + 3q + 35/12 q^2). Why beside C2: Wendland kernels have a non-negative
Fourier transform, so they do not pair at any neighbour number, and C4 keeps its error falling
as the neighbour number grows, which the growing-h/dx path (`discretization.h_scaling`) needs.
"""
import math

from numba import njit

from sphflow.plugin import Kernel

SIGMA = (0.0, 0.0, 9.0 / (4.0 * math.pi), 495.0 / (256.0 * math.pi))


@njit(cache=True)
def w(q, dim):
    if q >= 2.0:
        return 0.0
    a = 1.0 - 0.5 * q
    a2 = a * a
    return SIGMA[dim] * a2 * a2 * a2 * (1.0 + 3.0 * q + 35.0 / 12.0 * q * q)


@njit(cache=True)
def dw(q, dim):
    if q >= 2.0:
        return 0.0
    a = 1.0 - 0.5 * q
    a2 = a * a
    return -14.0 / 3.0 * SIGMA[dim] * q * (1.0 + 2.5 * q) * a2 * a2 * a


@njit(cache=True)
def d2w(q, dim):
    if q >= 2.0:
        return 0.0
    a = 1.0 - 0.5 * q
    a2 = a * a
    return -14.0 / 3.0 * SIGMA[dim] * a2 * a2 * (1.0 + 2.0 * q - 8.75 * q * q)


@njit(cache=True)
def dwq(q2, dim):
    if q2 >= 4.0:
        return 0.0
    q = math.sqrt(q2)
    a = 1.0 - 0.5 * q
    a2 = a * a
    return -14.0 / 3.0 * SIGMA[dim] * (1.0 + 2.5 * q) * a2 * a2 * a


KERNEL = Kernel(
    name="wendland_c4",
    support=2.0,
    w=w,
    dw=dw,
    d2w=d2w,
    dwq=dwq,
    default_h_over_dx=2.0,
    dims=(2, 3),
    reference="Wendland, Adv. Comput. Math. 4 (1995) 389; Dehnen & Aly, MNRAS 425 (2012) 1068, table 1",
)
