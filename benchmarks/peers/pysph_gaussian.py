"""PySPH's Gaussian as a sphflow kernel, so the peer benchmark can run sphflow with PySPH's form.

PySPH 1.0b2's ``Gaussian`` (pysph/base/kernels.py) is exp(-q^2) / (pi^(dim/2) h^dim), cut at
q = 3 without sphflow's renormalisation (which subtracts exp(-9) and rescales to integrate to one
over the support). Its gradient is 1.0012 times smaller in 2D. Not a plugin of the package: the
benchmark names it by target (``discretization.kernel=pysph_gaussian:KERNEL``) with this folder
on PYTHONPATH.
"""
import math

from numba import njit

from sphflow.plugin import Kernel

SIGMA = tuple(0.0 if d == 0 else math.pi ** (-d / 2) for d in range(4))


@njit(cache=True)
def w(q, dim):
    if q >= 3.0:
        return 0.0
    return SIGMA[dim] * math.exp(-q * q)


@njit(cache=True)
def dw(q, dim):
    if q >= 3.0:
        return 0.0
    return -2.0 * q * SIGMA[dim] * math.exp(-q * q)


@njit(cache=True)
def d2w(q, dim):
    if q >= 3.0:
        return 0.0
    return SIGMA[dim] * (4.0 * q * q - 2.0) * math.exp(-q * q)


@njit(cache=True)
def dwq(q2, dim):
    if q2 >= 9.0:
        return 0.0
    return -2.0 * SIGMA[dim] * math.exp(-q2)


KERNEL = Kernel(name="pysph_gaussian", support=3.0, w=w, dw=dw, d2w=d2w, dwq=dwq, default_h_over_dx=4.0 / 3.0,
                reference="PySPH 1.0b2, pysph/base/kernels.py, Gaussian")
