"""The stretching cube at t = 0: exact initial pressure and energetics, K = 10 for MG in 3D."""
import numpy as np
import pytest
from scipy.fft import dstn, idstn

from sphflow.plugin import Frame, SceneContext
from sphflow.loop.rhs import Physics, evaluate
from sphflow_std.scenes.cube_patch import SCENE
from sphflow_std.scenes.cube_pressure import initial_pressure, series_parts

CASE = "cases/stretch_cube.yaml"
RHO0, NU, C0 = 1.0, 0.05, 10.0  # cases/stretch_cube.yaml (Re = 20)
MU = RHO0 * NU
OPTS = SCENE.options()  # L = A0 = 1


def p(x, y, z):
    return initial_pressure(x, y, z, 1.0, 1.0, 1.0, MU)


def centres(res):
    g = (np.arange(res) + 0.5) / res - 0.5
    return np.meshgrid(g, g, g, indexing="ij")


# --------------------------------------------------------------------------------------------
# the pressure


def test_pressure_solves_the_poisson_problem():
    """lap p = -1.5 rho A0^2: the 7-point stencil at steps 2e-3 and 1e-3, Richardson-combined
    (the plain stencil errs by 8.5e-5 at 1e-3, the combination by 4e-10, round-off)."""
    rng = np.random.default_rng(0)
    x, y, z = rng.uniform(-0.4, 0.4, (3, 50))

    def lap(s):
        return (p(x + s, y, z) + p(x - s, y, z) + p(x, y + s, z) + p(x, y - s, z)
                + p(x, y, z + s) + p(x, y, z - s) - 6 * p(x, y, z)) / s**2

    np.testing.assert_allclose((4 * lap(1e-3) - lap(2e-3)) / 3, -1.5, atol=1e-8)


def test_pressure_takes_the_stress_free_face_values():
    """p = 2 mu n.D.n: +2 mu A0 on x = +-L/2, -mu A0 on the y and z faces, away from the edges.
    At 1e-8 from a face p is off by |grad p| 1e-8 < 1e-8 (measured 4e-9 and 6e-9)."""
    t = np.linspace(-0.3, 0.3, 7)
    n = np.full(7, 0.5 - 1e-8)
    for face, value in (((n, t, t[::-1]), 2 * MU), ((-n, t[::-1], t), 2 * MU),
                        ((t, n, t[::-1]), -MU), ((t[::-1], -n, t), -MU),
                        ((t, t[::-1], n), -MU), ((t[::-1], t, -n), -MU)):
        np.testing.assert_allclose(p(*face), value, atol=1e-8)


def test_pressure_series_representations_agree():
    """Each point picks Phi's axis and h_x or 1 - h_y - h_z by cost; the direct series of all
    four parts, in one fixed form, give the same p and h_x + h_y + h_z = 1 to round-off."""
    rng = np.random.default_rng(1)
    x, y, z = rng.uniform(-0.45, 0.45, (3, 200))
    parts = series_parts(x, y, z, 1.0)
    np.testing.assert_allclose(parts[:, 1:].sum(axis=1), 1.0, atol=1e-14)
    np.testing.assert_allclose(1.5 * parts[:, 0] + MU * (3 * parts[:, 1] - 1), p(x, y, z), atol=1e-14)
    # Phi is symmetric in x, y, z
    np.testing.assert_allclose(series_parts(z, x, y, 1.0)[:, 0], parts[:, 0], atol=1e-14)


def grid_pressure(cells):
    """Independent solve: 7-point Laplacian on (cells - 1)^3 nodes of the cube, the face values
    moved to the right-hand side, diagonalised by the type-I sine transform."""
    n, hg = cells - 1, 1.0 / cells
    b = np.full((n, n, n), 1.5)
    for axis, value in ((0, 2 * MU), (1, -MU), (2, -MU)):
        for end in (0, -1):
            idx = [slice(None)] * 3
            idx[axis] = end
            b[tuple(idx)] += value / hg**2
    lam = 4 * np.sin(np.arange(1, n + 1) * np.pi / (2 * cells)) ** 2 / hg**2
    B = dstn(b, type=1)
    B /= lam[:, None, None] + lam[None, :, None] + lam[None, None, :]
    return idstn(B, type=1)


def test_pressure_against_an_independent_grid_solver():
    """At the 8000 particle centres of L/dx = 20 (grid nodes for 80 and 160 cells), the grid
    error falls as h^2 (measured max 3.58e-4, 9.10e-5, ratio 3.93) and its Richardson
    extrapolation meets the series to 2.2e-6 (5.1e-8 farther than 0.2 L from every edge, where
    the face values jump). With 320 cells the extrapolation gives 1.2e-7 and 3.2e-9."""
    X, Y, Z = centres(20)
    exact = p(X, Y, Z).reshape(X.shape)
    grids = []
    for cells in (80, 160):
        idx = (2 * np.arange(20) + 1) * (cells // 40) - 1
        grids.append(grid_pressure(cells)[np.ix_(idx, idx, idx)])
    e80, e160 = (np.abs(g - exact).max() for g in grids)
    assert e160 < 1.2e-4 and 3.5 < e80 / e160 < 4.5
    extrapolated = np.abs((4 * grids[1] - grids[0]) / 3 - exact)
    dist = np.sort(np.stack([0.5 - abs(X), 0.5 - abs(Y), 0.5 - abs(Z)]), axis=0)
    assert extrapolated.max() < 5e-6
    assert extrapolated[dist[1] > 0.2].max() < 2e-7


# --------------------------------------------------------------------------------------------
# the scene and its energetics


def build(res):
    ctx = SceneContext(resolution=res, rho0=RHO0, nu=NU, c0=C0)
    return SCENE.build(OPTS, ctx), SCENE.reference(OPTS, ctx)


def test_scene_lattice_state_and_kinetic_energy():
    init, ref = build(8)
    dx = 1 / 8
    assert SCENE.dim(OPTS) == 3 and SCENE.spacing(OPTS, 8) == dx and SCENE.n_particles(OPTS, 8) == 512
    assert init.x.shape == (512, 3) and init.dx == dx
    np.testing.assert_allclose(np.unique(init.x), (np.arange(8) + 0.5) * dx - 0.5)
    np.testing.assert_allclose(init.v, init.x * [1.0, -0.5, -0.5])
    pressure = p(*init.x.T)
    np.testing.assert_allclose(init.rho, RHO0 + pressure / C0**2, rtol=1e-15)
    np.testing.assert_allclose(init.m, init.rho * dx**3, rtol=1e-15)
    # E_k = rho0 A0^2 L^5 / 16: the midpoint sum of x^2 dx^3 is L^5/12 (1 - (dx/L)^2) exactly
    ek = 0.5 * RHO0 * dx**3 * np.sum(init.v**2)
    assert ek == pytest.approx(ref["kinetic_energy_0"] * (1 - dx**2), rel=1e-13)
    assert ref["kinetic_energy_0"] == pytest.approx(1 / 16)
    assert ref["dEk_dt_0"] == pytest.approx(-3 * MU) and ref["morris_rate_0"] == pytest.approx(-1.5 * MU)


def initial_rhs(res, viscous):
    init, ref = build(res)
    phys = Physics(dim=3, h=4 / 3 * init.dx, rho0=RHO0, c0=C0, mu=MU)
    return init, ref, evaluate(init.x, init.v, init.rho, init.m, phys, "gaussian", viscous)


@pytest.mark.parametrize("resolution", [16, 20])
def test_initial_viscous_power(resolution):
    """P_V(0) = sum m u.a_visc against the exact -3 mu A0^2 L^3 (renormalised Gaussian,
    h/dx = 4/3, MG with K = 10): MG within 10% from L/dx = 20, Morris about half.

    For this linear field a_visc vanishes in the interior, so P_V comes from the free-surface
    layer and its deficit is O(dx); six faces make it larger than the square's (4.7% at 20).
    Measured MG 0.885, 0.915, 0.935, 0.961, 0.976 and Morris 0.413, 0.429, 0.440, 0.453, 0.462
    at L/dx = 16, 20, 24, 32, 40: the MG deficit 0.085 at 20 and its fall to 0.024 at 40 make
    the 10% the O(dx) layer's share at 20. The four-digit values are a regression guard in
    test_regression_pinned.py.
    """
    ratios = {}
    for viscous in ("monaghan_gingold", "morris"):
        init, ref, rhs = initial_rhs(resolution, viscous)
        ratios[viscous] = np.sum(init.m[:, None] * init.v * rhs.acc_viscous) / ref["dEk_dt_0"]
    if resolution >= 20:
        assert abs(ratios["monaghan_gingold"] - 1) < 0.10
    assert abs(ratios["morris"] - 0.5) < 0.10
    assert ratios["morris"] / ratios["monaghan_gingold"] == pytest.approx(0.5, abs=0.05)


def test_theoretical_dissipation_rates_on_the_linear_field():
    """The dissipation diagnostic on a frame of the initial state: the renormalised gradient is
    exact for u = A0 (x, -y/2, -z/2) and sum V = L^3 exactly, so -2 mu sum V D:D = -3 mu A0^2 L^3
    and -mu sum V |grad u|^2 = -1.5 mu A0^2 L^3 to round-off."""
    from sphflow_std.diagnostics.dissipation import DIAGNOSTIC

    init, ref, rhs = initial_rhs(16, "monaghan_gingold")
    grad = rhs.velocity_gradient(init.x, init.v, init.rho, init.m)
    np.testing.assert_allclose(grad, np.broadcast_to(np.diag([1.0, -0.5, -0.5]), grad.shape), atol=1e-12)
    frame = Frame(t=0.0, dim=3, h=rhs.phys.h, mu=MU, rho0=RHO0, c0=C0, x=init.x, v=init.v,
                  rho=init.rho, m=init.m, p=rhs.p, acc=rhs.acc, acc_viscous=rhs.acc_viscous,
                  drho=rhs.drho, reference=ref, _gradient=lambda: grad)
    rates = DIAGNOSTIC.compute(frame, None)
    assert rates["dissipation_2muDD"] == pytest.approx(ref["dEk_dt_0"], rel=1e-12)
    assert rates["dissipation_mu_gradu2"] == pytest.approx(ref["morris_rate_0"], rel=1e-12)


def test_case_file_gives_the_same_initial_power():
    """cases/stretch_cube.yaml through the registry and Simulation gives the P_V(0) of the
    scene evaluated directly (L/dx = 20, MG): the same numbers by two paths, to round-off."""
    from sphflow.model.compose import compose
    from sphflow.case.load import load_case
    from sphflow.run.simulation import Simulation

    sim = Simulation(compose(load_case(CASE, {})))
    frame = sim.frame(0.0)
    assert frame.dim == 3 and frame.x.shape == (8000, 3)
    ratio = np.sum(frame.m[:, None] * frame.v * frame.acc_viscous) / sim.reference["dEk_dt_0"]
    init, ref, rhs = initial_rhs(20, "monaghan_gingold")
    direct = np.sum(init.m[:, None] * init.v * rhs.acc_viscous) / ref["dEk_dt_0"]
    assert ratio == pytest.approx(direct, rel=1e-10)
