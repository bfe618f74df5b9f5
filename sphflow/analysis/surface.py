"""Section-IV tensors of a particle at depth d below a flat free surface (PHYSICS.md section 6).

The fluid is the half-space {r'_n <= d} seen from the particle (n the outward normal, t a
tangent), cut by the kernel support. Every component is a moment

    T = c * integral over the fluid of r_n^i r_t^j W'(s) / s^k dV'

with c and k fixed by the family (F: -K, 3; G: -K/2, 3; N: -2, 1; M: -1, 1). In polar (2D) or
spherical (3D) coordinates with q = s/h this is one radial integral

    T = c h^(i+j-k-1) * int_0^support w'(q) q^(dim-1+i+j-k) Omega(q) dq,

where Omega is the angular moment of e_n^i e_t^j over the fluid directions at radius s: the
full circle or sphere minus the cap e_n > d/s. Omega has closed forms (below), so only the
radial integral is done numerically; its integrand has a square-root kink at q = d/h, where the
cap appears, and the spline kernels have knots at integer q, so quad is given those points.
"""
from __future__ import annotations

from math import asin, ceil, comb, pi, sqrt

import numpy as np
import xarray as xr
from scipy.integrate import quad

from sphflow.model import registry
from sphflow.plugin import Kernel

# name: (family, i, j) with i normal and j tangential indices
COMPONENTS = {
    "hF_nnn": ("F", 3, 0),
    "hF_ntt": ("F", 1, 2),
    "hN_n": ("N", 1, 0),
    "G_nnnn": ("G", 4, 0),
    "G_nntt": ("G", 2, 2),
    "G_tttt": ("G", 0, 4),
    "M_nn": ("M", 2, 0),
    "M_tt": ("M", 0, 2),
}

_LONG_NAMES = {
    "F": "h F_{idx}: Monaghan-Gingold first-order tensor times h",
    "G": "G_{idx}: Monaghan-Gingold second-order tensor",
    "N": "h N_{idx}: Morris first-order vector times h",
    "M": "M_{idx}: Morris second-order tensor",
}


def _family(name: str, dim: int) -> tuple[float, int]:
    """Prefactor c and the power k of s in the denominator of a family's integrand."""
    K = 2 * (dim + 2)
    return {"F": (-K, 3), "G": (-K / 2, 3), "N": (-2.0, 1), "M": (-1.0, 1)}[name]


def _normal_moment(m: int, a: float, dim: int) -> float:
    """Integral of e_n^m over the cap of directions with e_n > a (a = -1: all directions).

    2D: the arc theta in [asin a, pi - asin a], e_n = sin theta, by the reduction formula
    (m = 1 and 3 give PHYSICS.md's A[sin] = 2c and A[sin^3] = 2(c - c^3/3), c = sqrt(1-a^2)).
    3D: the spherical cap cos(theta) = e_n in [a, 1], dOmega = d(cos theta) dphi.
    """
    if dim == 3:
        return 2 * pi * (1 - a ** (m + 1)) / (m + 1)
    if m == 0:
        return pi - 2 * asin(a)
    c = sqrt(1 - a * a)
    if m == 1:
        return 2 * c
    return 2 * a ** (m - 1) * c / m + (m - 1) / m * _normal_moment(m - 2, a, dim)


def _cap_moment(i: int, j: int, a: float, dim: int) -> float:
    """Integral of e_n^i e_t^j over the cap e_n > a, for even j.

    e_t^j = (1 - e_n^2)^(j/2) in 2D, times cos^j(phi) in 3D whose mean over phi is
    comb(j, j/2)/2^j, so the binomial expansion reduces it to normal moments.
    """
    mean_cos = 1.0 if dim == 2 else comb(j, j // 2) / 2**j
    half = j // 2
    return mean_cos * sum(
        (-1) ** l * comb(half, l) * _normal_moment(i + 2 * l, a, dim) for l in range(half + 1)
    )


def _component(kernel: Kernel, dim: int, x: float, name: str, epsrel: float) -> float:
    """One component at depth x = d/h: the radial integral over the fluid directions."""
    family, i, j = COMPONENTS[name]
    c, k = _family(family, dim)
    p = dim - 1 + i + j - k
    dw = kernel.dw.py_func
    full = _cap_moment(i, j, -1.0, dim)

    def integrand(q: float) -> float:
        a = x / q if q > x else 1.0  # no missing cap while the sphere of radius q is inside
        return dw(q, dim) * q**p * (full - _cap_moment(i, j, a, dim))

    support = kernel.support
    points = {float(n) for n in range(1, ceil(support))} | ({x} if 0 < x < support else set())
    value, _ = quad(
        integrand, 0.0, support, points=sorted(points) or None,
        epsabs=1e-14, epsrel=epsrel, limit=200,
    )
    return c * value


def surface_tensors(kernel: Kernel | str, dim: int, d_over_h, *, epsrel: float = 1e-10) -> xr.Dataset:
    """The F, G, N, M profiles of PHYSICS.md section 6 versus the depth d/h of the particle.

    ``kernel`` is a :class:`Kernel` or a registered kernel name; ``dim`` is 2 or 3 (3D uses
    spherical caps). n is the outward normal, t any tangent; components with an odd number of
    t indices vanish by symmetry and are not returned.

    F and N are reported times h: their integrands carry one power of s fewer than G and M, so
    with W(s) = w(s/h)/h^dim they scale as 1/h at fixed d/h (the 1/h free-surface singularity),
    and hF, hN, G, M are functions of d/h alone, independent of h. Deep in the fluid
    (d >= support) F = N = 0, G_nnnn = G_tttt = 3, G_nntt = 1 and M = 1; at d = 0 G and M are
    half of that.
    """
    if isinstance(kernel, str):
        kernel = registry.get("kernel", kernel)
    if dim not in (2, 3) or dim not in kernel.dims:
        raise ValueError(f"dim must be 2 or 3 and supported by kernel '{kernel.name}', got {dim}")
    x = np.atleast_1d(np.asarray(d_over_h, dtype=float))
    if x.ndim != 1 or np.any(x < 0):
        raise ValueError("d_over_h must be a 1-D array of depths >= 0")

    def variable(name: str):
        family, *_ = COMPONENTS[name]
        values = [_component(kernel, dim, xi, name, epsrel) for xi in x]
        attrs = {"long_name": _LONG_NAMES[family].format(idx=name.split("_")[1]), "units": "1"}
        return ("d_over_h", np.array(values), attrs)

    return xr.Dataset(
        {name: variable(name) for name in COMPONENTS},
        coords={"d_over_h": ("d_over_h", x, {"long_name": "depth below the free surface / h"})},
        attrs={
            "kernel": kernel.name,
            "dim": dim,
            "K": 2 * (dim + 2),
            "support": kernel.support,
            "description": "Section-IV tensors near a flat free surface, PHYSICS.md section 6",
        },
    )


def plot_surface_tensors(ds: xr.Dataset, path) -> None:
    """PNG of the first-order (hF, hN) and second-order (G, M) profiles versus d/h."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg  # Agg without pyplot state
    from matplotlib.figure import Figure

    fig = Figure(figsize=(10, 4), layout="constrained")
    FigureCanvasAgg(fig)
    first, second = fig.subplots(1, 2, sharex=True)
    for name, (family, *_) in COMPONENTS.items():
        ax = first if family in ("F", "N") else second
        ax.plot(ds["d_over_h"], ds[name], label=name)
    for ax, title in ((first, "first order, times h"), (second, "second order")):
        ax.set_xlabel("d / h")
        ax.set_title(title)
        ax.axhline(0.0, color="0.7", lw=0.5)
        ax.legend(fontsize="small")
    fig.suptitle(f"{ds.attrs['kernel']}, {ds.attrs['dim']}D, K = {ds.attrs['K']}")
    fig.savefig(path, dpi=120)
