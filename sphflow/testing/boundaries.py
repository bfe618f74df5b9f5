"""Conformance checks of a boundary handler (``sphflow.boundaries``), through the real pair loop.

A ``wall`` handler gets a tank the kit builds itself: water at rest, depth H = 1 m (10 rows,
dx = 0.1 m), width 2 m, walls on three sides in as many layers as the kernel support needs (the
side walls rising that far above the surface), g = 9.81 m/s^2, c0 = 10 sqrt(g H), rho0 = 1000,
in hydrostatic equilibrium (p from dp/ds = rho(p) g with the equation of state's own rho(p), so
any equation of state starts exact; wall particles hold the mass of that state continued into
the wall, so their volume is dx^2 as the fluid's). The kit advances it with its own explicit
stepping (not an integrator plugin): symplectic Euler on the acoustic pair, v kicked with the
pressure of rho_n, rho then advanced with the kicked velocity, neutrally stable at c0 dt = h/4
(the plain forward step on (v, rho) is not: it grows the acoustic modes), for t = sqrt(H / g)
(about 2.4 acoustic periods 4 H / c0 of the column).

``wall: rest``
    max |u| over the run <= sqrt(g dx), the speed of free fall through half a spacing (the
    surface rows, whose kernel the free surface truncates, start with an O(g) acceleration error
    and settle; beyond half a spacing a particle has left its place), and no fluid particle
    crosses a wall surface (half a spacing outside the outer fluid rows). Measured with
    dummy_wall: 0.057 sqrt(g dx) (0.056 m/s, at the surface rows beside the side walls; 0.056
    and 0.053 at H/dx = 20 and 40, and about the same from c0 = 5 to 20 sqrt(g H): the speed
    scales as sqrt(g dx), not as the acoustic g dx / c0); closest approach 0.499 dx.
``wall: hydrostatic pressure``
    The pressure of each fluid particle below the top two rows, averaged over the second half of
    the run (which averages out the acoustic oscillation), against the hydrostatic one at its
    mean height, within rho0 g dx / 2: the free surface of a particle lattice is known to half a
    spacing. Measured with dummy_wall: 0.021 rho0 g H (bound 0.05); a wall pressure without
    Adami's body-force term gives 0.11, with that term's sign flipped 0.34. The same tank at
    H/dx = 20 and 40 gives 0.013 and 0.0088 (bounds 0.025, 0.0125; without the body-force term
    0.083, 0.037): what the average leaves of the acoustic part converges like dx^0.6, slower
    than the bound, so the bound holds for the kit's resolution, not for every finer one.
``wall: momentum exchange``
    The force of the walls on the fluid, F_wall = sum_i m_i (a_i - g_i) over the fluid (the
    fluid-fluid pressure and viscous pairs cancel by antisymmetry), balances the weight at t = 0,
    where the state is exact: |F_y / (M g) - 1| <= dx / (4 H), the force of a wall pressure
    wrong by a quarter of one spacing's hydrostatic increment, and |F_x| / (M g) <= 1e-12 (the
    tank is mirror symmetric). Measured with dummy_wall: F_y / (M g) = 0.99892 (the lattice
    error of the kernel's moments: 1.08e-3, 1.07e-3, 1.06e-3 at H/dx = 10, 20, 40, and the same
    for c0 = 5-20 sqrt(g H)); without the body-force term 0.926, 0.964, 0.982 at H/dx = 10, 20,
    40 (three times the bound dx / 4H at each: the bound scales with what it must catch), sign
    flipped 0.854, no wall pressure 0.451. The mean over the run
    is reported too (0.99998); it equals M g + (change of momentum) / t by the momentum balance.

``wall: no-slip (Couette)`` (with a viscous operator, for a handler that declares no slip)
    Plane Couette flow u_x = S y between two walls of the handler, at rest below and sliding
    at S H above (a prescribed wall velocity along the wall), periodic along x, H/dx = 10: the
    flow is steady, so every fluid particle's viscous acceleration must vanish; bound nu S / 4dx,
    a quarter of what a first row left to carry the wall's shear stress alone gets (free slip).
    Measured with dummy_wall (Adami's 2 u_w - u~, not exact for a linear profile near the wall):
    MG 0.059, Morris 0.014 nu S / dx at the first row; with free slip instead 0.81 and 0.76.
    Walls whose viscous pairs see their own velocity (``wall_viscosity`` "wall") skip it: they
    are not exact for a linear profile either, and are not meant to impose no slip.
``wall: viscous drag (Couette)`` (with a viscous operator, for a handler whose walls carry it)
    In the same flow the fluid-wall viscous part of each fluid particle's acceleration
    (``acc_wall_viscous``) must pull it towards the nearer wall's velocity, never away (to
    round-off), and be nonzero somewhere: a wall viscosity of the wrong sign feeds energy in.

A ``periodic`` handler, with the options it declares in ``conformance`` (a periodic handler's
period has no default), on a lattice of spacing dx = (shortest period) / 16 that fills the period:

``periodic: uniform lattice``
    At rest with a uniform density every particle has the same number of neighbours, the count
    of lattice points inside the support of an infinite lattice, and zero acceleration and
    drho/dt (to 1e-12 of the scale p / (rho h) of one particle's pressure force).
``periodic: translation``
    A perturbed lattice (30 % jitter, random velocities, densities within 1 %) gives the same
    accelerations and drho/dt, particle by particle, after a translation by (0.37, 0.61, 0.29)
    of the period, wrapped back into the period and not wrapped (to 1e-12 of max |a|): minimum
    images across the seam, whichever side of it a particle sits.
``periodic: images``
    The perturbed lattice's accelerations and drho/dt against those of its central copy in a
    3^dim tiling of copies computed with no periodic axis (explicit images, a reference that
    does not use the seam handling), to 1e-12 of max |a|.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np
from numba import njit

from ..plugin import Boundary, Domain, EosContext, Force
from ..loop.rhs import Physics, RightHandSide
from ..loop.scheme import Chosen, Scheme, choose
from .base import Check, guarded, options_of, raise_failures, resolve, verdict

H, WIDTH, ROWS, G, RHO0 = 1.0, 2.0, 10, 9.81, 1000.0
C0 = 10.0 * math.sqrt(G * H)
CFL = 0.25
ROUNDOFF = 1e-12
SHEAR = 1.0  # S of the Couette checks, 1/s
PERIOD_CELLS = 16
SHIFT = (0.37, 0.61, 0.29)


@njit(cache=True)
def _add_uniform(x, t, prm, acc):
    for i in range(x.shape[0]):
        for k in range(x.shape[1]):
            acc[i, k] += prm[k]


UNIFORM_GRAVITY = Force(name="kit_gravity", add=_add_uniform, parameters=lambda opts, dim: np.zeros(dim),
                        reference="the conformance kit's own uniform body force")


def _cells(lo, counts, dx) -> np.ndarray:
    """Cell centres (i + 1/2) dx of counts[k] cells along each axis from the corner lo: (N, dim)."""
    axes = [lo[k] + (np.arange(counts[k]) + 0.5) * dx for k in range(len(counts))]
    return np.column_stack([a.ravel() for a in np.meshgrid(*axes, indexing="ij")])


def _hydrostatic(eos: Chosen, depth: np.ndarray) -> np.ndarray:
    """p at the given depths below the surface: dp/ds = rho(p) g from p = 0, the equation of
    state's own rho(p) (RK4 in steps of H/2000, far below the tolerances here)."""
    from scipy.interpolate import interp1d

    prm = eos.plugin.parameters(EosContext(rho0=RHO0, c0=C0), eos.opts)
    steps = 2000
    ds = (depth.max() + H) / steps
    p, table = 0.0, [0.0]

    def f(q):
        return eos.plugin.density(q, prm) * G

    for _ in range(steps):
        k1 = f(p)
        k2 = f(p + 0.5 * ds * k1)
        k3 = f(p + 0.5 * ds * k2)
        p += ds / 6.0 * (k1 + 2 * k2 + 2 * k3 + f(p + ds * k3))
        table.append(p)
    return interp1d(np.arange(steps + 1) * ds, np.array(table), kind="cubic")(np.maximum(depth, 0.0))



def _wall_parameters(wall: Chosen, dx: float, h: float, kernel):
    """The wall handler's parameters for the kit's own set-up (one wall set, 2D)."""
    domain = Domain(dim=2, dx=dx, h=h, support=kernel.plugin.support, wall_sets=("wall",))
    return wall.plugin.parameters(wall.opts, domain) if wall.plugin.parameters else None

class Tank:
    """Fluid rows [0, nf) then the wall particles of the kit's tank, with its right-hand side."""

    def __init__(self, wall: Chosen, kernel: Chosen, eos: Chosen, viscous: Chosen | None, nu: float):
        self.dx = dx = H / ROWS
        self.h = kernel.plugin.default_h_over_dx * dx
        layers = math.ceil(kernel.plugin.support * self.h / dx - 1e-9)
        nx = round(WIDTH / dx)
        fluid = _cells((0.0, 0.0), (nx, ROWS), dx)
        box = _cells((-layers * dx, -layers * dx), (nx + 2 * layers, ROWS + 2 * layers), dx)
        inside = (box[:, 0] > 0.0) & (box[:, 0] < WIDTH) & (box[:, 1] > 0.0)
        walls = box[~inside]
        normal = np.stack([(walls[:, 0] < 0.0) * 1.0 - (walls[:, 0] > WIDTH), (walls[:, 1] < 0.0) * 1.0], axis=1)
        normal /= np.linalg.norm(normal, axis=1, keepdims=True)  # the nearest face's, into the fluid; corners diagonal
        self.x = np.ascontiguousarray(np.vstack([fluid, walls]))
        self.nf, n = len(fluid), len(self.x)
        p = _hydrostatic(eos, H - self.x[:, 1])
        eprm = eos.plugin.parameters(EosContext(rho0=RHO0, c0=C0), eos.opts)
        self.rho = np.array([eos.plugin.density(q, eprm) for q in p])
        self.m = self.rho * dx * dx
        self.v = np.zeros_like(self.x)
        self.mass = float(self.m[: self.nf].sum())
        self.below_top = fluid[:, 1] < H - 2 * dx
        scheme = Scheme(kernel=kernel, eos=eos, viscous=viscous, wall=wall,
                        forces=((UNIFORM_GRAVITY, np.array([0.0, -G])),),
                        wall_parameters=_wall_parameters(wall, dx, self.h, kernel))
        self.rhs = RightHandSide(n, Physics(dim=2, h=self.h, rho0=RHO0, c0=C0, mu=RHO0 * nu), scheme,
                                 n_fluid=self.nf, wall_normal=normal)
        self.eos = eos

    def wall_force(self, acc) -> np.ndarray:
        """sum_i m_i (a_i - g_i) over the fluid, in units of the weight M g."""
        nf = self.nf
        return (self.m[:nf, None] * (acc - self.rhs.g[:nf])).sum(axis=0) / (self.mass * G)

    def run(self) -> dict:
        nf, x, v, rho, m, rhs = self.nf, self.x, self.v, self.rho, self.m, self.rhs
        f0 = self.wall_force(rhs(0.0, x, v, rho, m)[0]).copy()
        t_end = math.sqrt(H / G)
        steps = math.ceil(t_end / (CFL * min(self.h / C0, math.sqrt(self.h / G))))
        dt, t = t_end / steps, 0.0
        umax, gap, fsum = 0.0, math.inf, np.zeros(2)
        p_mean, y_mean, samples, blown = np.zeros(nf), np.zeros(nf), 0, None
        for step in range(steps):
            acc, _ = rhs(t, x, v, rho, m)
            fsum += self.wall_force(acc)
            v[:nf] += dt * acc
            x[:nf] += dt * v[:nf]
            t += dt
            _, drho = rhs(t, x, v, rho, m)
            rho[:nf] += dt * drho
            if not (np.isfinite(x[:nf]).all() and np.isfinite(v[:nf]).all()):
                blown = step + 1
                break
            umax = max(umax, float(np.sqrt((v[:nf] ** 2).sum(axis=1)).max()))
            gap = min(gap, float(x[:nf, 0].min()), float(WIDTH - x[:nf, 0].max()), float(x[:nf, 1].min()))
            if step >= steps // 2:
                p_mean += rhs.p[:nf]
                y_mean += x[:nf, 1]
                samples += 1
        p_mean, y_mean = p_mean / max(samples, 1), y_mean / max(samples, 1)
        p_exact = _hydrostatic(self.eos, H - y_mean)
        perr = np.abs(p_mean - p_exact)[self.below_top] / (RHO0 * G * H)
        return {"f0": f0, "f_mean": fsum / steps, "umax": umax, "gap": gap, "perr": float(perr.max()),
                "steps": steps, "t_end": t_end, "blown": blown}


def _wall_checks(label, handler: Boundary, chosen: Chosen, kernel, eos, viscous, nu) -> list[Check]:
    tank = Tank(chosen, kernel, eos, viscous, nu)
    if handler.check is not None:
        handler.check(chosen.opts, Domain(dim=2, dx=tank.dx, h=tank.h, support=kernel.plugin.support,
                                          wall_sets=("wall",)))
    r = tank.run()
    dx, speed = tank.dx, math.sqrt(G * tank.dx)
    where = f"tank H/dx = {ROWS}, {r['steps']} steps to t = {r['t_end']:.3g} s"
    rest = r["umax"] <= speed and r["gap"] > 0.0 and r["blown"] is None
    if r["blown"] is not None:
        where += f"; the state became non-finite at step {r['blown']}"
    f0y, f0x = float(r["f0"][1]), float(r["f0"][0])
    f_ok = abs(f0y - 1.0) <= dx / (4 * H) and abs(f0x) <= ROUNDOFF
    return [
        Check(label, "boundary", "wall: rest", 2, verdict(rest),
              f"max |u| = {r['umax']:.3g} m/s = {r['umax'] / speed:.3f} sqrt(g dx) (bound 1); closest approach of "
              f"the fluid to a wall surface {r['gap'] / dx:.3f} dx (must stay > 0); {where}", r["umax"] / speed),
        Check(label, "boundary", "wall: hydrostatic pressure", 2, verdict(r["perr"] <= dx / (2 * H)),
              f"max |p - p_hydrostatic| below the top two rows, averaged over the second half = {r['perr']:.3g} "
              f"rho0 g H (bound dx / 2H = {dx / (2 * H):g}); {where}", r["perr"]),
        Check(label, "boundary", "wall: momentum exchange", 2, verdict(f_ok),
              f"F_wall / (M g) at t = 0: y {f0y:.5f} (bound |F_y/Mg - 1| <= dx/4H = {dx / (4 * H):g}), x {f0x:.1e} "
              f"(bound {ROUNDOFF:g}); mean over the run y {r['f_mean'][1]:.5f}", abs(f0y - 1.0)),
        *_couette_checks(label, chosen, kernel, eos, viscous, nu),
    ]


def _couette_flow(chosen: Chosen, kernel, eos, viscous, nu):
    """Plane Couette flow u_x = S y between the handler's walls, at rest below and sliding at S H
    above, periodic along x, H/dx = ROWS: one right-hand side of it, the fluid's velocity, and
    the scale nu S / dx of the acceleration of a row that carries the wall's shear stress alone."""
    dx, shear, columns = H / ROWS, SHEAR, PERIOD_CELLS
    h = kernel.plugin.default_h_over_dx * dx
    layers = math.ceil(kernel.plugin.support * h / dx - 1e-9)
    fluid = _cells((0.0, 0.0), (columns, ROWS), dx)
    below, above = _cells((0.0, -layers * dx), (columns, layers), dx), _cells((0.0, H), (columns, layers), dx)
    x = np.ascontiguousarray(np.vstack([fluid, below, above]))
    nf, n = len(fluid), len(x)
    v = np.zeros_like(x)
    v[:nf, 0] = shear * fluid[:, 1]
    v[n - len(above):, 0] = shear * H
    rho = np.full(n, RHO0)
    scheme = Scheme(kernel=kernel, eos=eos, viscous=viscous, wall=chosen, period=(columns * dx, 0.0),
                    wall_parameters=_wall_parameters(chosen, dx, h, kernel))
    rhs = RightHandSide(n, Physics(dim=2, h=h, rho0=RHO0, c0=C0, mu=RHO0 * nu), scheme, n_fluid=nf)
    rhs(0.0, x, v, rho, rho * dx * dx)
    return rhs, v[:nf, 0], fluid[:, 1], nu * shear / dx


def _couette_checks(label, chosen: Chosen, kernel, eos, viscous, nu) -> list[Check]:
    """Both Couette checks, on one right-hand side of the flow where a wall carries viscous force."""
    names = ("wall: no-slip (Couette)", "wall: viscous drag (Couette)")
    if viscous is None:
        return [Check(label, "boundary", name, 2, "skip", "no viscous operator given (viscous=...)") for name in names]
    mode = chosen.plugin.viscous_velocity(chosen.opts)
    if mode in (None, "mirrored"):
        why = ("free slip: the walls carry no viscous force" if mode is None else
               "free slip: the walls see the fluid's own tangential velocity, mirrored, and drag it towards none")
        return [Check(label, "boundary", name, 2, "skip", why) for name in names]
    flow = _couette_flow(chosen, kernel, eos, viscous, nu)
    if mode != "extrapolated":
        steady = Check(label, "boundary", names[0], 2, "skip", "the walls impose no slip only with the extrapolated "
                                                              "velocity (here their own velocity)")
    else:
        steady = _no_slip(label, names[0], flow)
    return [steady, _wall_drag(label, names[1], flow)]


def _no_slip(label, name, flow) -> Check:
    """Steady Couette flow: at walls that impose no slip every viscous acceleration vanishes."""
    rhs, _, _, scale = flow
    worst = float(np.abs(rhs.acc_viscous).max() / scale)
    return Check(label, "boundary", name, 2, verdict(worst <= 0.25),
                 f"max |a_visc| = {worst:.3g} nu S / dx in steady Couette flow, H/dx = {ROWS} (bound 1/4: a wall "
                 f"that imposed no slip would leave the first row about 1 nu S / dx)", worst)


def _wall_drag(label, name, flow) -> Check:
    """A wall that carries viscous force drags each fluid particle it acts on towards its own
    velocity (the fluid-wall viscous part, ``acc_wall_viscous``, has the sign of u_wall - u along
    the flow), and acts on some. Judged on the rows within the kernel's reach of one wall only (a
    kernel reaching across the channel drags the middle rows both ways)."""
    rhs, u, y, scale = flow
    reach = rhs.kernel.support * rhs.phys.h
    one_wall = (y < reach) != (y > H - reach)
    u_wall = np.where(y < 0.5 * H, 0.0, SHEAR * H)  # the nearer wall's velocity
    a = rhs.split.acc_wall_viscous[:, 0] / scale
    against = float(np.max((-a * np.sign(u_wall - u))[one_wall], initial=0.0))  # the largest push away from it
    acted = float(np.abs(a).max())
    return Check(label, "boundary", name, 2, verdict(against <= ROUNDOFF * max(acted, 1.0) and acted > ROUNDOFF),
                 f"fluid-wall viscous acceleration along the flow: largest {acted:.3g} nu S / dx (must be > 0), "
                 f"largest away from the nearer wall's velocity {against:.3g} (must be 0 to round-off), "
                 f"H/dx = {ROWS}", against)


def _lattice_offsets(radius_over_dx: float, dim: int) -> int:
    """Lattice points (other than the origin) strictly inside the radius, of an infinite lattice."""
    r = int(math.ceil(radius_over_dx))
    grid = np.stack(np.meshgrid(*([np.arange(-r, r + 1)] * dim), indexing="ij"), -1).reshape(-1, dim)
    d2 = (grid**2).sum(axis=1)
    return int(((d2 > 0) & (d2 < radius_over_dx**2)).sum())


def _periodic_checks(label, handler: Boundary, opts, kernel, eos, viscous, nu) -> list[Check]:
    names = ["periodic: uniform lattice", "periodic: translation", "periodic: images"]
    dims = [d for d in (2, 3) if _accepts(handler, opts, d)]
    if not dims:
        return [Check(label, "boundary", n, None, "skip", "the options give a period for no dimension") for n in names]
    dim = dims[0]
    period = np.array(handler.period(opts, dim), dtype=float)
    if not (period > 0).all():
        return [Check(label, "boundary", n, dim, "skip", f"not periodic on every axis: {tuple(period)}") for n in names]
    dx = period.min() / PERIOD_CELLS
    counts = np.round(period / dx).astype(int)
    if np.abs(counts * dx - period).max() > 1e-9 * period.max():
        return [Check(label, "boundary", n, dim, "skip", f"periods {tuple(period)} are not whole multiples of "
                                                          f"{dx:g}") for n in names]
    h = _off_lattice_h(kernel.plugin, dim) * dx
    if handler.check is not None:
        handler.check(opts, Domain(dim=dim, dx=dx, h=h, support=kernel.plugin.support, wall_sets=()))
    scheme = Scheme(kernel=kernel, eos=eos, viscous=viscous, period=tuple(period))
    x = _cells((0.0,) * dim, counts, dx)
    n = len(x)
    rhs = RightHandSide(n, Physics(dim=dim, h=h, rho0=RHO0, c0=C0, mu=RHO0 * nu), scheme)
    rho, m = np.full(n, 1.01 * RHO0), np.full(n, 1.01 * RHO0 * dx**dim)
    acc, drho = rhs(0.0, x, np.zeros_like(x), rho, m)
    expected = _lattice_offsets(kernel.plugin.support * h / dx, dim)
    counts_seen = np.unique(rhs.npairs)
    p = float(rhs.p[0])
    scale = 2.0 * abs(p) / (rho[0] * h) if p else 1.0
    worst = float(np.abs(acc).max()) / scale
    uniform_ok = len(counts_seen) == 1 and counts_seen[0] == expected and worst <= ROUNDOFF and not drho.any()
    out = [Check(label, "boundary", names[0], dim, verdict(uniform_ok),
                 f"{n} particles, neighbour counts {sorted(counts_seen.tolist())[:4]} (expected all {expected}); "
                 f"max |a| = {worst:.1e} p/(rho h) (tolerance {ROUNDOFF:g}), max |drho/dt| = {np.abs(drho).max():.1e} (must be 0)",
                 worst)]
    rng = np.random.default_rng(17)
    xj = x + rng.uniform(-0.3, 0.3, x.shape) * dx
    v = rng.normal(size=x.shape)
    rho = RHO0 * rng.uniform(0.99, 1.01, n)
    m = rho * dx**dim
    base = [a.copy() for a in rhs(0.0, np.ascontiguousarray(xj), v, rho.copy(), m)]
    shift = np.array(SHIFT[:dim]) * period
    moved = xj + shift
    worst = 0.0
    for xs in (moved - period * np.floor(moved / period), moved):
        rhs.neighbours.invalidate()
        got = rhs(0.0, np.ascontiguousarray(xs), v, rho.copy(), m)
        worst = max(worst, float(np.abs(got[0] - base[0]).max() / np.abs(base[0]).max()),
                    float(np.abs(got[1] - base[1]).max() / np.abs(base[1]).max()))
    out.append(Check(label, "boundary", names[1], dim, verdict(worst <= ROUNDOFF),
                     f"accelerations and drho/dt after a translation by {tuple(SHIFT[:dim])} of the period, wrapped "
                     f"and not: max difference {worst:.1e} of max |a| (tolerance {ROUNDOFF:g})", worst))
    worst = _against_images(scheme, Physics(dim=dim, h=h, rho0=RHO0, c0=C0, mu=RHO0 * nu), period, xj, v, rho, m, base)
    out.append(Check(label, "boundary", names[2], dim, verdict(worst <= ROUNDOFF),
                     f"against the central copy of a {'x'.join(['3'] * dim)} tiling with no periodic axis: max "
                     f"difference {worst:.1e} of max |a| (tolerance {ROUNDOFF:g})", worst))
    return out


def _against_images(scheme: Scheme, phys: Physics, period, x, v, rho, m, base) -> float:
    """Largest difference of (a, drho/dt) from those the same particles get with explicit image
    copies around them and no periodic axis (a reference independent of the seam handling)."""
    dim, n = x.shape[1], len(x)
    shifts = np.stack(np.meshgrid(*([np.arange(-1, 2)] * dim), indexing="ij"), -1).reshape(-1, dim)
    shifts = shifts[np.argsort((shifts**2).sum(axis=1), kind="stable")]  # the central copy first
    tiled = np.ascontiguousarray(np.vstack([x + s * period for s in shifts]))
    copies = len(shifts)
    rhs = RightHandSide(len(tiled), phys, dataclasses.replace(scheme, period=()), n_fluid=len(tiled))
    acc, drho = rhs(0.0, tiled, np.tile(v, (copies, 1)), np.tile(rho, copies), np.tile(m, copies))
    return max(float(np.abs(acc[:n] - base[0]).max() / np.abs(base[0]).max()),
               float(np.abs(drho[:n] - base[1]).max() / np.abs(base[1]).max()))


def _accepts(handler: Boundary, opts, dim: int) -> bool:
    try:
        return len(handler.period(opts, dim)) == dim
    except ValueError:
        return False


def _off_lattice_h(kernel, dim: int) -> float:
    """h/dx near the kernel's default with no lattice point within 1e-6 of the support radius
    (a pair exactly at the cut-off is in or out by rounding, which would blur the count)."""
    h = kernel.default_h_over_dx
    while True:
        r2 = (kernel.support * h) ** 2
        k = np.arange(0, int(kernel.support * h) + 2)
        d2 = np.add.outer(k**2, k**2).ravel() if dim == 2 else np.add.outer(np.add.outer(k**2, k**2), k**2).ravel()
        if np.abs(d2 / r2 - 1.0).min() > 1e-6:
            return h
        h *= 0.99


def boundary_checks(handler, *, options=None, kernel="gaussian", eos="linear", viscous: str | None = None,
                    nu: float = 1e-3, target: str | None = None) -> list[Check]:
    """Every check of a boundary handler (a registered name, a "module:attribute" target or the
    object) with ``options`` (a mapping or its options model; default its defaults), its role's
    set-up run through the pair loop with ``kernel``, ``eos`` and, if given, ``viscous`` (at
    kinematic viscosity ``nu``)."""
    handler, ht, label = resolve("boundary", handler, target)
    if not isinstance(handler, Boundary):
        return [Check(label, "boundary", "plugin object", None, "fail", f"{type(handler).__name__} is not a Boundary")]
    try:
        opts = options_of(handler, options)
    except ValueError as exc:  # a periodic handler's period has no default: it must declare its test options
        why = str(exc).splitlines()[0]
        return [Check(label, "boundary", "options", None, "skip", f"its default options are invalid ({why}); give "
                                                                  "options= or declare them in conformance")]
    k, e = choose("kernel", kernel), choose("eos", eos)
    visc = choose("viscous", viscous) if viscous else None
    if handler.role == "wall":
        if ht is None:
            return [Check(label, "boundary", "import target", None, "fail",
                          "cannot find the module attribute holding this handler; pass target='module:attribute'")]
        run = lambda: _wall_checks(label, handler, Chosen(label, handler, ht, opts), k, e, visc, nu)  # noqa: E731
        names = ["wall: rest", "wall: hydrostatic pressure", "wall: momentum exchange", "wall: no-slip (Couette)",
                 "wall: viscous drag (Couette)"]
    elif handler.role == "periodic":
        run = lambda: _periodic_checks(label, handler, opts, k, e, visc, nu)  # noqa: E731
        names = ["periodic: uniform lattice", "periodic: translation", "periodic: images"]
    else:
        return [Check(label, "boundary", "role", None, "fail", f"unknown role {handler.role!r} (wall or periodic)")]
    return guarded(label, "boundary", names, None, run)


def check_boundary(handler, **kwargs) -> list[Check]:
    """Run :func:`boundary_checks`; raise AssertionError naming each property that broke."""
    return raise_failures("boundary handler", boundary_checks(handler, **kwargs))
