"""Dummy walls (Adami, Hu & Adams 2012) and periodic axes through whole runs of the CLI.

The hydrostatic tank's exact answer is rest with p = rho0 g (H - y) (the issue's acceptance
bounds were max |u| below 1% of sqrt(g H) over 10 sqrt(H/g) and |p - rho0 g (H - y)| below 2% of
rho0 g H below the top two rows). The weakly compressible fluid's own rest state lies 0.39% (L2)
above it, the model's compressibility, recorded as pressure_compressibility beside the scheme's
error against that rest state, pressure_equilibrium_error. The bounds at the CI resolution
H/dx = 20 and, as a slow test, the case's 40 follow the measured spread (2026-12-20, 1 thread;
TANK_BOUNDS, the larger of the two values rounded up in the second digit):

| H/dx | max speed / sqrt(g H) | p error below the top two rows / rho0 g H | pressure_equilibrium_error_l2 (end) |
|---|---|---|---|
| 20 | 0.00535 | 0.00554 | 0.00571 |
| 24 | 0.00428 | 0.00544 | 0.00430 |
| 40 | 0.00188 | 0.00595 | 0.00231 |

At 40 no neighbouring size was run (a tank at H/dx 30-48 takes 30-60 min on the shared machine):
its bounds are its own values rounded up, a guard on the trend from 20 and 24. The model's
compressibility (0.386% L2 at every size) is checked against its closed form, and the scene's
masses against the compressible weight to round-off (test_the_tanks_masses_weigh_...).
"""
import numpy as np
import pytest
import xarray as xr

from sphflow.io.output import snapshots
from support import sphflow

TANK = "cases/hydrostatic_tank.yaml"
POISEUILLE = "cases/poiseuille.yaml"


def run(tmp_path, case, *sets):
    res = sphflow("run", case, "--out", tmp_path, *[a for s in sets for a in ("--set", s)])
    assert res.returncode == 0, res.stderr
    return xr.open_dataset(res.stdout.strip().splitlines()[-1])


def refused(tmp_path, case, *sets):
    """(stderr) of a case that must be refused as bad input: exit 2, one message, no traceback."""
    res = sphflow("run", case, "--out", tmp_path, *[a for s in sets for a in ("--set", s)])
    assert res.returncode == 2, (res.stdout, res.stderr)
    assert "Traceback" not in res.stderr and len(res.stderr.strip().splitlines()) == 1, res.stderr
    assert not list(tmp_path.glob("*.nc*"))
    return res.stderr


# Bounds of the tank at each tested H/dx: the larger of the values measured there and at a
# neighbouring H/dx (40: its own), rounded up in the second digit (module docstring). Speed over sqrt(g H);
# pressure below the top two rows over rho0 g H; pressure_equilibrium_error_l2 at t_end.
TANK_BOUNDS = {20: {"speed": 0.0054, "pressure_below": 0.0056, "equilibrium_l2": 0.0058},
               40: {"speed": 0.0019, "pressure_below": 0.0060, "equilibrium_l2": 0.0024}}


def check_tank(ds, bounds):
    assert ds.attrs["status"] == "completed"
    snaps = snapshots(ds)
    fluid = snaps.particle_set.values == snaps.particle_set.attrs["flag_meanings"].split().index("fluid")
    H, W, g, rho0, c0 = 1.0, 2.0, 9.81, 1000.0, 31.32091953
    x, v, p = snaps.x.values[:, fluid], snaps.v.values[:, fluid], snaps.p.values[:, fluid]
    speed = np.sqrt((v**2).sum(-1)).max()
    assert speed < bounds["speed"] * np.sqrt(g * H)
    assert x[..., 1].min() > 0.0 and x[..., 0].min() > 0.0 and x[..., 0].max() < W  # nothing through a wall
    below = x[0, :, 1] < H - 2 * float(ds.attrs["dx"])
    error = np.abs(p[-1] - rho0 * g * (H - x[-1, :, 1]))[below].max() / (rho0 * g * H)
    assert error < bounds["pressure_below"]
    # pressure_error over all rows, the surface's included: the scene starts from rho0 g (H - y)
    assert ds.pressure_error_max.values[0] < 1e-12 and error <= ds.pressure_error_max.values[-1]
    # the scheme against its own equilibrium, at the end
    assert ds.pressure_equilibrium_error_l2.values[-1] < bounds["equilibrium_l2"]
    # the model's compressibility on the lattice at t = 0 against the closed form g z^2 / (2 c0^2) of
    # the quadratic weight (g / (2 c0^2)) sqrt(sum z^4 / sum z^2), its max (g / (2 c0^2)) max z; the
    # diagnostic's exponential rest state differs at O(g H / c0^2) relative (measured 0.28%, 0.03%)
    z = H - x[0, :, 1]
    closed_l2, closed_max = g / (2 * c0**2) * np.sqrt((z**4).sum() / (z**2).sum()), g / (2 * c0**2) * z.max()
    assert ds.pressure_compressibility_l2.values[0] == pytest.approx(closed_l2, rel=0.005)
    assert ds.pressure_compressibility_max.values[0] == pytest.approx(closed_max, rel=0.005)


def test_hydrostatic_tank_stays_at_rest_with_hydrostatic_pressure(tmp_path):
    with run(tmp_path, TANK, "discretization.resolution=20") as ds:
        check_tank(ds, TANK_BOUNDS[20])
        assert ds.attrs["n_fluid_particles"] == 800 and ds.attrs["n_particles"] > 800
        assert ds.particle_set.attrs["flag_meanings"] == "fluid wall"


@pytest.mark.slow
def test_hydrostatic_tank_at_the_case_resolution(tmp_path):
    with run(tmp_path, TANK) as ds:
        check_tank(ds, TANK_BOUNDS[40])


def test_the_tanks_masses_weigh_the_compressible_equilibrium():
    """An independent check of the scene's masses and of its ``equilibrium_pressure``. The scene
    sets rho = rho0 (1 + g z / c0^2) at depth z and m = rho dx^2, so g x (mass above a cell's top,
    per unit width) is rho0 g z (1 + g z / (2 c0^2)) at that top (the midpoint rule is exact on a
    linear density): round-off. The scene's equilibrium (the exponential rest state of the
    settled column, at the lattice positions) is that weight at each particle's own depth to
    (g H / c0^2)^2 / 6 = 1.7e-5 of rho0 g H, its O(eps^2) terms."""
    from sphflow.model.compose import compose
    from sphflow.case.load import load_case

    model = compose(load_case(TANK, {"discretization.resolution": 20}))
    opts, ctx = model.case.scene.opts, model.scene_context
    state = model.scene.build(opts, ctx)
    x, m, dx = state.x, state.m, state.dx
    H, g, rho0, c0 = opts.H, opts.g, ctx.rho0, ctx.c0

    def weight(z):
        return rho0 * g * z * (1.0 + g * z / (2.0 * c0**2))

    column = np.floor(x[:, 0] / dx).astype(int)  # particles sit at cell centres (i + 1/2) dx
    above = np.array([m[(column == column[i]) & (x[:, 1] > x[i, 1])].sum() for i in range(len(m))])
    np.testing.assert_allclose(g * above / dx, weight(H - x[:, 1] - dx / 2), rtol=0, atol=1e-12 * rho0 * g * H)
    eps = g * H / c0**2
    np.testing.assert_allclose(model.scene.equilibrium_pressure(opts, ctx, x, 0.0), weight(H - x[:, 1]), rtol=0,
                               atol=1.001 * eps**2 / 6 * rho0 * g * H)


def test_a_scene_with_walls_needs_a_wall_handler(tmp_path):
    err = refused(tmp_path, TANK, "physics.boundaries=[]", "discretization.resolution=20")
    assert "has walls" in err and "dummy_wall" in err


def test_walls_thinner_than_the_kernel_support_are_refused(tmp_path):
    err = refused(tmp_path, TANK, "scene.wall_layers=2", "discretization.resolution=20")
    assert "thinner than the kernel support" in err and "at least 4" in err


def test_a_period_that_is_not_the_scene_period_is_refused(tmp_path):
    err = refused(tmp_path, POISEUILLE, "physics.boundaries.1.period=[1.1e-3, null]")
    assert "period" in err and "0.0011" in err


def test_a_period_that_is_not_a_whole_number_of_spacings_is_refused(tmp_path):
    err = refused(tmp_path, POISEUILLE, "scene.length=1.025e-3", "physics.boundaries.1.period=[1.025e-3, null]")
    assert "whole number" in err


def test_a_period_too_short_for_the_kernel_is_refused(tmp_path):
    err = refused(tmp_path, POISEUILLE, "discretization.resolution=10")
    assert "shorter than three kernel supports" in err


def test_a_force_along_a_periodic_axis_needs_a_wall_that_carries_viscous_force(tmp_path):
    err = refused(tmp_path, POISEUILLE, "physics.boundaries.0.slip=free_slip")
    assert "accelerate forever" in err


def test_walls_of_their_own_velocity_resist_a_force_along_a_periodic_axis():
    res = sphflow("validate", POISEUILLE, "--set", "physics.boundaries.0.slip=wall_velocity")
    assert res.returncode == 0, res.stderr


def test_the_budget_counts_the_viscous_pairs_of_walls_of_their_own_velocity():
    """acc_wall_viscous (the energy budget's fluid-wall viscous work) is what the wall pairs add
    to the viscous acceleration: the walls' own velocity against free slip, in Couette flow."""
    from sphflow.loop.scheme import choose
    from sphflow.testing.boundaries import _couette_flow

    def flow(slip):
        return _couette_flow(choose("boundary", "dummy_wall", {"slip": slip}), choose("kernel", "gaussian"),
                             choose("eos", "linear"), choose("viscous", "artificial"), 1e-3)[0]

    own, free = flow("wall_velocity"), flow("free_slip")
    part = own.split.acc_wall_viscous
    assert np.abs(part).max() > 0.0
    np.testing.assert_allclose(own.acc_viscous - free.acc_viscous, part, rtol=0, atol=1e-12 * np.abs(part).max())


def test_a_wall_moving_across_itself_is_refused():
    from sphflow.model.checks import moving_walls_are_tangent
    from sphflow.model.compose import compose
    from sphflow.case.load import load_case
    from sphflow.errors import CaseError
    from sphflow.plugin import SetState

    model = compose(load_case(POISEUILLE))
    x, normal = np.zeros((3, 2)), np.tile([0.0, 1.0], (3, 1))

    def lid(velocity):
        return {"lid": SetState("wall", x, np.tile(velocity, (3, 1)), np.ones(3), np.ones(3), normal)}

    moving_walls_are_tangent(lid([1e-3, 0.0]), model)
    with pytest.raises(CaseError, match="not tangent"):
        moving_walls_are_tangent(lid([1e-3, 1e-4]), model)


def mirrored_wall_flow(slip):
    """One fluid particle half a spacing above a flat wall (three layers, symmetric about it),
    moving along the wall and towards it, and one right-hand side of it with walls of ``slip``."""
    from sphflow.loop.rhs import Physics, RightHandSide
    from sphflow.loop.scheme import Scheme, choose

    dx, u = 0.01, np.array([1.0, -0.2])
    wall = np.array([[k * dx, -(layer + 0.5) * dx] for layer in range(3) for k in range(-8, 9)])
    x = np.ascontiguousarray(np.vstack([[0.0, 0.5 * dx], wall]))
    v = np.zeros_like(x)
    v[0] = u
    rho = np.full(len(x), 1000.0)
    scheme = Scheme(kernel=choose("kernel", "gaussian"), eos=choose("eos", "linear"),
                    viscous=choose("viscous", "artificial"), wall=choose("boundary", "dummy_wall", {"slip": slip}))
    rhs = RightHandSide(len(x), Physics(dim=2, h=4 / 3 * dx, rho0=1000.0, c0=10.0, mu=1e-3), scheme, n_fluid=1,
                        wall_normal=np.tile([0.0, 1.0], (len(wall), 1)))
    rhs(0.0, x, v, rho, rho * dx * dx)
    return rhs, u


def test_mirrored_walls_see_the_fluid_reflected_in_the_wall():
    """slip: mirrored: a wall particle that one fluid particle reaches takes its velocity with the
    normal part reversed (one reached by none, its own); so the fluid-wall viscous force on it is
    along the normal, pushing it off the wall it approaches, with no drag along the wall, where the
    walls' own velocity (slip: wall_velocity) drags it back."""
    rhs, u = mirrored_wall_flow("mirrored")
    reached = np.abs(rhs.vv[1:]).sum(axis=1) > 0.0
    assert 0 < reached.sum() < len(reached)
    np.testing.assert_array_equal(rhs.vv[1:][reached], np.tile([u[0], -u[1]], (reached.sum(), 1)))
    along, off = rhs.split.acc_wall_viscous[0]
    assert off > 0.0 and abs(along) <= 1e-12 * off
    drag = mirrored_wall_flow("wall_velocity")[0].split.acc_wall_viscous[0, 0]
    assert drag < -1e-3 * off


def test_mirroring_walls_need_unit_normals():
    from types import SimpleNamespace

    from sphflow.case.load import load_case
    from sphflow.errors import CaseError
    from sphflow.model.checks import mirroring_walls_have_normals
    from sphflow.model.compose import compose

    model = compose(load_case(TANK, {"physics.boundaries.0.slip": "mirrored"}))

    def start(normal):
        return SimpleNamespace(particles=SimpleNamespace(wall_normal=normal))

    mirroring_walls_have_normals(model, start(np.tile([0.6, 0.8], (4, 1))))
    with pytest.raises(CaseError, match="unit normals; scene 'hydrostatic_tank' gives normals of length 1 to 2"):
        mirroring_walls_have_normals(model, start(np.array([[0.6, 0.8], [0.0, 2.0]])))
    with pytest.raises(CaseError, match="does not give"):
        mirroring_walls_have_normals(model, start(None))
