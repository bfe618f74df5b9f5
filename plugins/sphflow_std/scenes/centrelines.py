"""Particle velocities sampled on the cavity's centrelines, against Ghia et al. (1982).

The velocity at a point is the first-order (linear) moving-least-squares fit of the fluid
particles' velocities with Gaussian weights V_j exp(-r^2/h^2) within 3h: exact for a linear
field, also next to a wall where the support holds fluid on one side only (a plain Shepard
average there is biased towards the interior's values). A run's profiles are averaged over its
snapshots from ``since`` on, which removes most of the acoustic and particle noise of a
weakly compressible steady state.
"""
import numpy as np
from scipy.spatial import cKDTree

from sphflow.io.output import snapshots

from . import ghia


def sample(x, v, vol, h, points):
    """u(points) (M, dim) from particles x (N, dim), v (N, dim), volumes vol (N,)."""
    tree = cKDTree(x)
    out = np.empty((len(points), v.shape[1]))
    for k, p in enumerate(points):
        j = np.asarray(tree.query_ball_point(p, 3.0 * h), dtype=int)
        d = x[j] - p
        w = vol[j] * np.exp(-(d * d).sum(axis=1) / h**2)
        basis = np.column_stack([np.ones(len(j)), d])
        moments = basis.T @ (w[:, None] * basis)
        out[k] = np.linalg.solve(moments, basis.T @ (w[:, None] * v[j]))[0]
    return out


def centreline_velocities(x, v, vol, h, L, U, tables):
    """Per table (I, II): the SPH velocity per lid speed at the table's interior points, u on
    the vertical centreline x = L/2 (table I), v on the horizontal one y = L/2 (table II)."""
    out = []
    for profile in tables:
        s = profile.coordinate[profile.interior]
        if profile.table == "I":
            points, column = np.column_stack([np.full_like(s, 0.5), s]), 0
        else:
            points, column = np.column_stack([s, np.full_like(s, 0.5)]), 1
        out.append(sample(x, v, vol, h, L * points)[:, column] / U)
    return out


def ghia_deviation(ds, since):
    """{table_I_rms, table_I_max, table_II_rms, table_II_max}: |SPH - Ghia| per lid speed at the
    tables' interior points, of the profiles averaged over the snapshots of run ``ds`` (a
    lid_driven_cavity output) at t >= since."""
    tables = ghia.load(round(float(ds.attrs["reference_reynolds"])))
    L, U, h = float(ds.attrs["reference_L"]), float(ds.attrs["reference_U"]), float(ds.attrs["h"])
    snaps = snapshots(ds)
    fluid = snaps.particle_set.values == snaps.particle_set.attrs["flag_meanings"].split().index("fluid")
    since_then = np.flatnonzero(snaps.snapshot_time.values >= since)
    if not len(since_then):
        raise ValueError(f"the run has no snapshot at t >= {since:g} s")
    mean = [0.0, 0.0]
    for k in since_then:
        x, v, rho = snaps.x.values[k][fluid], snaps.v.values[k][fluid], snaps.rho.values[k][fluid]
        # the volumes m / rho up to the common factor m (the scene's masses are all rho0 dx^2)
        for i, sampled in enumerate(centreline_velocities(x, v, 1.0 / rho, h, L, U, tables)):
            mean[i] = mean[i] + sampled / len(since_then)
    return deviation(tables, mean)


def deviation(tables, sampled):
    """{table_<I|II>_rms, table_<I|II>_max}: |SPH - Ghia| per lid speed at each table's interior
    points, from the sampled velocities of :func:`centreline_velocities`."""
    out = {}
    for profile, values in zip(tables, sampled):
        miss = values - profile.velocity[profile.interior]
        out[f"table_{profile.table}_rms"] = float(np.sqrt(np.mean(miss**2)))
        out[f"table_{profile.table}_max"] = float(np.abs(miss).max())
    return out
