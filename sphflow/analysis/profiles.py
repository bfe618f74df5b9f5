"""The free-surface singularity along a line to the surface: continuous and discrete <div V>.

The paper's figure 6 plots <div V>_y along the symmetry axis x = 0 of the stretching square at
t = 0 for decreasing h: zero in the bulk and a spike within the kernel support of y = +-L/2
that grows like 1/h (PHYSICS.md 5, 6). Two forms of the same operators give it here:

* continuous: the smoothed MG and Morris integrals of PHYSICS.md 1.1-1.2 (no eps) applied to
  u = A0 (x, -y) on the square |x|, |y| <= L/2, by Gauss-Legendre quadrature in polar
  coordinates about each point. The reach of the fluid along a direction has kinks only where
  a circle of the kernel's knots (the support among them) crosses an edge line, and towards the
  corners, so the angle is split there (and the radius at the knots) and each panel's integrand
  is smooth: the quadrature converges spectrally, and doubling the nodes measures what is left;
* discrete: one right-hand side at t = 0 on the particles of a case (any scene with an entry
  that declares its ``profile_axis``), rho a_visc of the line of particles nearest that axis.

The surface value is the discrete value at the particle nearest the surface; its log-log
slope against h is -1 where n.D.n != 0 (the square) and the h-scaled value h <div V>/mu is
then resolution-independent.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cache
from itertools import product
from math import acos, asin, atan2, ceil, pi

import numba
import numpy as np
import xarray as xr

from sphflow.model import registry
from sphflow.model.compose import compose
from sphflow.case.load import load_case
from sphflow.errors import CaseError
from sphflow.plugin import Kernel
from sphflow.run.simulation import Simulation

COMPONENTS = ("normal", "tangential")
ROUNDOFF = 1e-10  # surface values below this fraction of the profile's largest are zero


# ---------------------------------------------------------------------------------------------
# continuous form


def continuous_operators() -> list[str]:
    """The registered viscous operators that give their continuous (smoothed) form, the
    integrand g of <div V>(r) = -(mu/h^2) int dtheta int dq w'(q) g(u(r + h q e) - u(r), e)."""
    return [n for n in registry.names("viscous") if getattr(registry.get("viscous", n), "continuous", None)]


def _integrand(name: str):
    op = registry.get("viscous", name)
    if getattr(op, "continuous", None) is None:
        raise CaseError(f"viscous operator '{name}' gives no continuous form; those that do: "
                        f"{', '.join(continuous_operators()) or 'none'}")
    return op.continuous


@cache
def _dw(kernel: Kernel):
    """The kernel's w'(q) as a numpy ufunc (the plugin's numba function is scalar)."""
    return numba.vectorize(["float64(float64, int64)"])(kernel.dw.py_func)


@cache
def _gauss(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Gauss-Legendre nodes and weights on [0, 1]."""
    t, w = np.polynomial.legendre.leggauss(n)
    return 0.5 * (t + 1.0), 0.5 * w


def _graded(angle: float, delta: float) -> list[float]:
    """Panel edges at angle +- delta (2^k - 1): geometric towards a kink whose edge-limited panel
    has a singular continuation (the direction parallel to the edge) at distance delta."""
    if delta <= 0.0:
        return [angle]
    steps = delta * (2.0 ** np.arange(1, int(np.log2(pi / (2 * delta) + 1)) + 1) - 1)
    return [angle, *(angle + steps), *(angle - steps)]


def _kinks(point, radii, half: float) -> np.ndarray:
    """Panel edges in [0, 2 pi]: where a circle of the kernel's knots (the support among them)
    meets an edge line, graded (see ``_graded``), and towards the corners."""
    x0, y0 = point
    kinks = [atan2(cy - y0, cx - x0) for cy in (-half, half) for cx in (-half, half)]
    for radius, c in product(radii, (-half, half)):
        if abs(c - y0) <= radius:
            a, delta = asin((c - y0) / radius), asin(abs(c - y0) / radius)
            kinks += _graded(a, delta) + _graded(pi - a, delta)
        if abs(c - x0) <= radius:
            a, delta = acos((c - x0) / radius), asin(abs(c - x0) / radius)
            kinks += _graded(a, delta) + _graded(-a, delta)
    return np.unique(np.concatenate([[0.0, 2 * pi], np.mod(kinks, 2 * pi)]))


def _reach(point, e: np.ndarray, radius: float, half: float) -> np.ndarray:
    """Distance from the point to the square's edge along each direction, capped at the support."""
    point = np.asarray(point)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.where(e > 0, (half - point) / e, np.where(e < 0, (-half - point) / e, np.inf))
    return np.minimum(radius, t.min(axis=-1))


def _nodes(point, h: float, kernel: Kernel, half: float, n: int):
    """Directions e (A, 2), radii q (A, P, n) and weights of int dtheta int dq over fluid and support."""
    t, wt = _gauss(n)
    knots = np.array([0.0, *range(1, ceil(kernel.support)), kernel.support])
    edges = _kinks(point, h * knots[1:], half)
    theta = (edges[:-1, None] + np.diff(edges)[:, None] * t).ravel()
    e = np.column_stack([np.cos(theta), np.sin(theta)])
    lo, width = knots[:-1], np.diff(knots)
    length = np.clip(_reach(point, e, kernel.support * h, half)[:, None] / h - lo, 0.0, width)
    q = lo[:, None] + length[..., None] * t
    weight = (np.diff(edges)[:, None] * wt).ravel()[:, None, None] * length[..., None] * wt
    return e, q, weight


def smoothed_operators(kernel: Kernel, velocity, point, h: float, half: float, mu: float,
                       viscous=(), n: int = 12) -> dict[str, np.ndarray]:
    """<div V> of each named operator at ``point`` of the square |x|, |y| <= half.

    ``velocity`` maps positions (..., 2) to velocities (..., 2); n is the number of
    Gauss-Legendre nodes per angular and per radial panel.
    """
    e, q, weight = _nodes(point, h, kernel, half, n)
    directions = e[:, None, None, :]
    du = velocity(np.asarray(point) + h * q[..., None] * directions) - velocity(np.asarray(point))
    kernel_weight = (weight * _dw(kernel)(q, 2))[..., None]
    return {name: -(mu / h**2) * (kernel_weight * _integrand(name)(du, directions)).sum(axis=(0, 1, 2))
            for name in viscous}


def _axis_profile(kernel, h, s, half, A0, mu, viscous, n) -> np.ndarray:
    """(viscous, s) y-components on the axis x = 0 of the stretching square."""
    def velocity(r):
        return A0 * np.stack([r[..., 0], -r[..., 1]], axis=-1)

    values = [smoothed_operators(kernel, velocity, (0.0, si), h, half, mu, viscous, n) for si in s]
    return np.array([[v[name][1] for v in values] for name in viscous])


def continuous_profiles(kernel: Kernel | str, h, s, *, L: float = 1.0, A0: float = 1.0, mu: float = 1.0,
                        viscous=None, nodes: int = 12) -> xr.Dataset:
    """<div V>_y of the continuous operators along x = 0 of the stretching square, over (h, s).

    s is the coordinate y along the axis. Computed with ``nodes`` and 2 ``nodes`` Gauss points
    per panel; the finer result is returned and the largest change between the two, relative
    to the largest |value|, is the attribute ``quadrature_change_on_doubling``.
    """
    kernel = registry.get("kernel", kernel) if isinstance(kernel, str) else kernel
    h, s = np.atleast_1d(np.asarray(h, float)), np.atleast_1d(np.asarray(s, float))
    viscous = [name for name in (viscous or continuous_operators())
               if getattr(registry.get("viscous", name), "continuous", None)]
    if np.any(np.abs(s) > L / 2):
        raise ValueError("continuous_profiles: the points must lie in the square, |s| <= L/2")

    def table(n):
        return np.stack([_axis_profile(kernel, hk, s, L / 2, A0, mu, viscous, n) for hk in h], axis=1)

    coarse, fine = table(nodes), table(2 * nodes)
    change = float(np.abs(fine - coarse).max() / max(np.abs(fine).max(), 1e-300))
    return xr.Dataset(
        {"div_V_continuous": (("viscous", "h", "s"), fine,
                              {"units": "kg m-2 s-2",
                               "long_name": "<div V>_y of the continuous operator (no eps) on x = 0"})},
        coords={"viscous": list(viscous), "h": ("h", h, {"units": "m"}),
                "s": ("s", s, {"units": "m", "long_name": "y on the axis x = 0"})},
        attrs={"kernel": kernel.name, "L": L, "A0": A0, "mu": mu, "quadrature_nodes": 2 * nodes,
               "quadrature_change_on_doubling": change},
    )


# ---------------------------------------------------------------------------------------------
# discrete form


LINE = "the particle line nearest the axis, on its clockwise side where two are as near (square: x = +dx/2)"


def axis_particles(x: np.ndarray, axis: Axis, dx: float) -> tuple[np.ndarray, np.ndarray]:
    """Indices and s of the line of particles nearest the axis, ordered towards the surface.

    Where two lines are equally near (the square's columns at x = +-dx/2) the one on the
    clockwise side is taken: x = +dx/2 on the square.
    """
    s, offset = (x @ axis.basis.T).T
    tol = 1e-6 * dx
    inside = (s >= axis.start - tol) & (s <= axis.end + tol)
    nearest = inside & (np.abs(offset) <= np.abs(offset[inside]).min() + tol)
    line = np.flatnonzero(nearest & (offset <= offset[nearest].min() + tol))
    line = line[np.argsort(s[line])]
    return line, s[line]


@dataclass
class DiscreteProfile:
    resolution: int
    h: float
    mu: float
    s: np.ndarray  # (rows,)
    div_V: np.ndarray  # (rows, 2): normal, tangential


def discrete_profile(case_path, viscous: str, resolution: int, overrides=None) -> DiscreteProfile:
    """rho a_visc on the axis particles after one right-hand side at t = 0."""
    if resolution < 2:
        raise CaseError(f"resolution {resolution}: must be at least 2")
    fixed = {"discretization.resolution": resolution, "physics.viscous": viscous}
    if clash := set(fixed) & set(overrides or {}):
        raise CaseError(f"{', '.join(sorted(clash))}: set by the profile's resolutions and operators, not by --set")
    case = load_case(case_path, {**fixed, **(overrides or {})})
    model = compose(case)
    if not hasattr(model.scene, "profile_axis"):
        raise CaseError(f"{case_path}: scene '{case.scene.name}' declares no profile axis (profile_axis)")
    if model.viscous is None:
        raise CaseError(f"{case_path}: the case is inviscid (fluid.nu = 0): no viscous term to profile")
    axis = model.scene.profile_axis(case.scene.opts)
    frame = Simulation(model).frame(0.0)
    line, s = axis_particles(frame.x, axis, model.dx)
    div_V = (frame.rho[line, None] * frame.acc_viscous[line]) @ axis.basis.T
    return DiscreteProfile(resolution, model.h, model.mu, s, div_V)


def surface_slope(h: np.ndarray, surface: np.ndarray, scale: np.ndarray) -> float:
    """Least-squares slope of log|surface| against log h; NaN for fewer than two h or where the
    surface value is zero to roundoff (below ROUNDOFF times ``scale``, the profile's largest |value|)."""
    if len(h) < 2 or np.any(np.abs(surface) <= ROUNDOFF * scale):
        return float("nan")
    return float(np.polyfit(np.log(h), np.log(np.abs(surface)), 1)[0])


def _padded(rows: list[np.ndarray]) -> np.ndarray:
    """Arrays of different lengths as one, NaN after each one's end."""
    out = np.full((len(rows), max(len(r) for r in rows), *rows[0].shape[1:]), np.nan)
    for k, r in enumerate(rows):
        out[k, : len(r)] = r
    return out


def discrete_profiles(case_path, resolutions, viscous=None, overrides=None) -> xr.Dataset:
    """The axis profiles, surface values and their slopes against h, over (viscous, component, h)."""
    viscous = list(viscous or continuous_operators())
    resolutions = sorted(set(resolutions))
    if not resolutions:
        raise CaseError("give at least one resolution")
    runs = [[discrete_profile(case_path, v, r, overrides) for r in resolutions] for v in viscous]
    h = np.array([p.h for p in runs[0]])
    div_V = np.stack([_padded([p.div_V for p in per]) for per in runs])  # (viscous, h, row, component)
    surface = np.stack([[p.div_V[-1] for p in per] for per in runs])  # (viscous, h, component)
    scale = np.stack([[np.abs(p.div_V).max() for p in per] for per in runs])  # (viscous, h)
    slope = [[surface_slope(h, surface[v, :, c], scale[v]) for c in range(2)] for v in range(len(viscous))]
    mu = runs[0][0].mu
    dims = ("viscous", "component", "h")
    return xr.Dataset(
        {
            "div_V_discrete": (("viscous", "component", "h", "row"), div_V.transpose(0, 3, 1, 2),
                               {"units": "kg m-2 s-2", "long_name": "rho a_visc of the axis particles at t = 0"}),
            "s_particle": (("h", "row"), _padded([p.s for p in runs[0]]),
                           {"units": "m", "long_name": "axis coordinate of the axis particles"}),
            "surface": (dims, surface.transpose(0, 2, 1),
                        {"units": "kg m-2 s-2", "long_name": "rho a_visc at the particle nearest the surface"}),
            "h_surface": (dims, surface.transpose(0, 2, 1) * h / mu,
                          {"units": "s-1", "long_name": "h rho a_visc / mu at the particle nearest the surface"}),
            "slope": (("viscous", "component"), np.array(slope),
                      {"units": "1", "long_name": "d log|surface| / d log h (NaN: zero to roundoff)"}),
        },
        coords={"viscous": list(viscous), "component": list(COMPONENTS), "h": ("h", h, {"units": "m"}),
                "resolution": ("h", resolutions)},
        attrs={"mu": mu},
    )


def profile_dataset(case_path, resolutions, viscous=None, overrides=None, points: int = 801) -> xr.Dataset:
    """Discrete profiles of a case and, on a scene that declares its initial field the linear
    strain of a square (the stretching square), the continuous ones at the same h."""
    viscous = list(viscous or continuous_operators())
    ds = discrete_profiles(case_path, resolutions, viscous, overrides)
    case = load_case(case_path, overrides)
    scene = registry.get("scene", case.scene.name)
    axis = scene.profile_axis(case.scene.opts)
    attrs = {"case": str(case_path), "scene": case.scene.name, "kernel": case.discretization.kernel.name,
             "axis_direction": list(axis.direction), "axis_start": axis.start, "axis_end": axis.end,
             "plotted": " ".join(axis.plotted), "axis_label": axis.label, "component_symbols": " ".join(axis.symbols),
             "resolution_label": axis.resolution, "line": LINE,
             "components": "normal along the axis (outward at the surface), tangential turned counter-clockwise"}
    square = getattr(scene, "strain_square", None)
    if square is not None and any(getattr(registry.get("viscous", v), "continuous", None) for v in viscous):
        L, A0 = square(case.scene.opts)
        continuous = continuous_profiles(case.discretization.kernel.name, ds.h.values,
                                         np.linspace(-L / 2, L / 2, points), L=L, A0=A0,
                                         mu=ds.attrs["mu"], viscous=viscous)
        ds = xr.merge([ds, continuous], combine_attrs="no_conflicts")
    return ds.assign_attrs(attrs)


# ---------------------------------------------------------------------------------------------
# figure


def plot_profiles(ds: xr.Dataset, path) -> None:
    """The paper's figure 6: one row per operator, one column per plotted component, one colour per
    h; discrete values as points, continuous curves as lines."""
    from matplotlib import colormaps
    from matplotlib.backends.backend_agg import FigureCanvasAgg  # Agg without pyplot state
    from matplotlib.figure import Figure

    viscous, plotted = list(ds.viscous.values), ds.attrs["plotted"].split()
    fig = Figure(figsize=(5 * len(plotted) + 2, 3.2 * len(viscous)), layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(len(viscous), len(plotted), sharex=True, squeeze=False)
    colours = colormaps["viridis"](np.linspace(0.0, 0.85, ds.sizes["h"]))
    for (i, name), (j, component) in product(enumerate(viscous), enumerate(plotted)):
        ax = axes[i, j]
        for k, colour in enumerate(colours):
            sel = ds.isel(h=k).sel(viscous=name)
            ax.plot(sel.s_particle, sel.div_V_discrete.sel(component=component), "o", ms=2.5,
                    color=colour, label=f"{ds.attrs['resolution_label']} = {int(sel.resolution)}")
            if "div_V_continuous" in ds and component == "normal" and not sel.div_V_continuous.isnull().all():
                ax.plot(ds.s, sel.div_V_continuous, "-", lw=1, color=colour)
        ax.axhline(0.0, color="0.7", lw=0.5)
        symbol = ds.attrs["component_symbols"].split()[COMPONENTS.index(component)]
        ax.set_title(f"{name}: <div V>_{symbol} ({component})", fontsize="medium")
        ax.set_ylabel(f"<div V>_{symbol} [kg m-2 s-2]")
        ax.set_xlabel(ds.attrs["axis_label"])
        ax.legend(fontsize="x-small", loc="best")
    lines = ", lines continuous" if "div_V_continuous" in ds else ""
    fig.suptitle(f"{ds.attrs['scene']} at t = 0, {ds.attrs['kernel']} kernel: points discrete{lines}")
    fig.savefig(path, dpi=120)
