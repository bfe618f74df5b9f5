"""PySPH's Gaussian as a sphflow kernel, so the peer benchmark can run sphflow with PySPH's form.

PySPH 1.0b2's ``Gaussian`` (pysph/base/kernels.py) is exp(-q^2) / (pi^(dim/2) h^dim), cut at
q = 3 without sphflow's renormalisation (which subtracts exp(-9) and rescales to integrate to one
over the support): sphflow's Gaussian times SCALE, plus SIGMA exp(-9) inside the support. Its
gradient is 1.0012 times smaller in 2D. Not a plugin of the package: the benchmark registers it
as the kernel ``pysph_gaussian`` with this folder on PYTHONPATH.
"""
import math

from numba import njit

from sphflow.plugin import Kernel
from sphflow_std.kernels import gaussian as renormalised

SIGMA = tuple(0.0 if d == 0 else math.pi ** (-d / 2) for d in range(4))
SCALE = tuple(0.0 if d == 0 else SIGMA[d] / renormalised.SIGMA[d] for d in range(4))
FLOOR = tuple(s * renormalised.E9 for s in SIGMA)


@njit(cache=True)
def w(q, dim):
    if q >= 3.0:
        return 0.0
    return SCALE[dim] * renormalised.w(q, dim) + FLOOR[dim]


@njit(cache=True)
def dw(q, dim):
    return SCALE[dim] * renormalised.dw(q, dim)


@njit(cache=True)
def d2w(q, dim):
    return SCALE[dim] * renormalised.d2w(q, dim)


@njit(cache=True)
def dwq(q2, dim):
    return SCALE[dim] * renormalised.dwq(q2, dim)


KERNEL = Kernel(name="pysph_gaussian", support=3.0, w=w, dw=dw, d2w=d2w, dwq=dwq, default_h_over_dx=4.0 / 3.0,
                reference="PySPH 1.0b2, pysph/base/kernels.py, Gaussian")
