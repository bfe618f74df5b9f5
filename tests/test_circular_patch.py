"""The circular-patch scene and the radial force (PHYSICS.md 4)."""
import math

import numpy as np
import pydantic
import pytest

from sphflow.plugin import SceneContext
from sphflow_std.forces.radial import FORCE
from sphflow_std.scenes.circular_patch import SCENE
from sphflow_std.scenes.rotating_reference import RotatingPatchReference

RHO0, NU, C0 = 1000.0, 1e-3, 3.0
LAYOUTS = ("rings", "lattice")


def options(**kw):
    return SCENE.options(**kw)


def build(resolution, c0=C0, **kw):
    opts = options(**kw)
    return opts, SCENE.build(opts, SceneContext(resolution=resolution, rho0=RHO0, nu=NU, c0=c0))


def test_options():
    opts = options()
    assert (opts.R, opts.l2, opts.omega0, opts.beta, opts.layout) == (1.0, 0.1, 1.0, math.pi / 8, "rings")
    with pytest.raises(pydantic.ValidationError):
        options(layout="hexagonal")
    with pytest.raises(pydantic.ValidationError):
        options(radius=1.0)
    assert SCENE.dim(opts) == 2 and SCENE.spacing(opts, 40) == 1.0 / 40


@pytest.mark.parametrize("layout", LAYOUTS)
@pytest.mark.parametrize("resolution", [1, 7, 40])
def test_particle_count_and_geometry(layout, resolution):
    opts, s = build(resolution, layout=layout)
    assert s.x.shape == (SCENE.n_particles(opts, resolution), 2) == s.v.shape
    assert s.rho.shape == s.m.shape == (s.x.shape[0],) and s.dx == opts.R / resolution
    assert np.hypot(*s.x.T).max() < opts.R
    assert np.unique(np.round(s.x / s.dx, 9), axis=0).shape == s.x.shape  # no duplicates


def test_rings():
    opts, s = build(5)
    r = np.hypot(*s.x.T) / s.dx
    radii, counts = np.unique(np.round(r, 9), return_counts=True)
    np.testing.assert_allclose(radii, np.arange(5) + 0.5)
    np.testing.assert_array_equal(counts, [3, 9, 16, 22, 28])


@pytest.mark.parametrize("layout", LAYOUTS)
def test_volume_mass_pressure(layout):
    opts, s = build(50, layout=layout)
    area = np.sum(s.m / s.rho)
    if layout == "rings":
        assert area == pytest.approx(math.pi * opts.R**2, rel=1e-13)
    else:  # the staircase of lattice cells
        assert abs(area - math.pi * opts.R**2) < 2 * math.pi * opts.R * s.dx
        np.testing.assert_allclose(s.m / s.rho, s.dx**2, rtol=1e-14)
    assert np.all(s.m > 0)
    p = C0**2 * (s.rho - RHO0)
    assert p.min() >= 0.0 and p.max() == pytest.approx(2.80e-2 * RHO0, rel=2e-3)


def test_velocity_is_the_initial_rotation():
    opts, s = build(20)
    r = np.hypot(*s.x.T)
    ref = RotatingPatchReference(opts.R, opts.l2, opts.omega0, NU, RHO0)
    np.testing.assert_allclose(np.einsum("ij,ij->i", s.x, s.v), 0.0, atol=1e-15)
    np.testing.assert_allclose(np.hypot(*s.v.T), ref.omega_initial(r) * r, rtol=1e-14)


@pytest.mark.parametrize("layout, order", [("rings", 1.9), ("lattice", 0.9)])
def test_discrete_energy_and_momentum_converge(layout, order):
    """½Σm|u|² and Σ m x×u tend to E_k(0) and L(0); c0 is large so that ρ = ρ0 to 1e-9.

    The rings are a midpoint rule in r (second order); the clipped lattice's staircase makes it
    converge irregularly (errors 1e-2, 1.2e-3, 6e-4 here), so only order 0.9 is asserted."""
    errors = []
    for resolution in (25, 50, 100):
        opts, s = build(resolution, c0=1e4, layout=layout)
        ref = SCENE.reference(opts, SceneContext(resolution=resolution, rho0=RHO0, nu=NU, c0=1e4))
        kinetic = 0.5 * np.sum(s.m * np.sum(s.v**2, axis=1))
        angular = np.sum(s.m * (s.x[:, 0] * s.v[:, 1] - s.x[:, 1] * s.v[:, 0]))
        errors.append([kinetic / ref["kinetic_energy_0"] - 1, angular / ref["angular_momentum_0"] - 1])
    errors = np.abs(errors)
    assert np.all(errors[-1] < 1e-3)
    assert np.all(np.log2(errors[0] / errors[-1]) / 2 > order), errors


def test_reference_values():
    opts = options()
    ctx = SceneContext(resolution=10, rho0=RHO0, nu=NU, c0=C0)
    ref = SCENE.reference(opts, ctx)
    assert ref["dEk_dt_0"] / RHO0 == pytest.approx(-1.7250e-4, abs=5e-9)
    assert ref["kinetic_energy_0"] / RHO0 == pytest.approx(6.6077e-2, abs=5e-7)
    assert ref["morris_rate_0"] / RHO0 == pytest.approx(-5.8491e-4, abs=5e-9)
    assert ref["angular_momentum_0"] == pytest.approx(math.pi * RHO0 * 0.28427 / 2, rel=2e-5)
    assert all(isinstance(v, float) for v in ref.values())
    series = SCENE.reference_series(opts, ctx)
    assert isinstance(series, RotatingPatchReference) and (series.nu, series.rho0) == (NU, RHO0)
    assert series.dEk_dt(0.0) == ref["dEk_dt_0"]


def test_radial_force():
    opts = FORCE.options()
    assert opts.beta == math.pi / 8 and FORCE.name == "radial"
    prm = FORCE.parameters(opts, 2)
    x = np.random.default_rng(1).normal(size=(50, 2))
    acc = np.ones_like(x)
    FORCE.add(x, 0.0, prm, acc)
    np.testing.assert_allclose(acc, 1.0 - (math.pi / 8) ** 2 * x, rtol=1e-15)


def test_radial_force_balances_initial_pressure():
    """−ω² r e_r = −∇p/ρ0 + g: the scene's pressure holds the patch in equilibrium with the force."""
    opts = options()
    ref = RotatingPatchReference(opts.R, opts.l2, opts.omega0, NU, RHO0)
    r = np.linspace(0.05, 0.95, 10)
    x = np.column_stack([r, np.zeros_like(r)])
    g = np.zeros_like(x)
    FORCE.add(x, 0.0, FORCE.parameters(FORCE.options(beta=opts.beta), 2), g)
    h = 1e-6
    dp = (ref.pressure_initial(r + h, opts.beta) - ref.pressure_initial(r - h, opts.beta)) / (2 * h)
    np.testing.assert_allclose(-ref.omega_initial(r) ** 2 * r, -dp / RHO0 + g[:, 0], atol=1e-8)
