"""The conformance kit (sphflow.testing): every installed plugin passes it, and deliberately wrong
operators and kernels (tests/broken_plugins.py) fail it with a message naming what broke.

Also the two operators this kit was written alongside: Espanol-Revenga is MG for lambda = mu and
Morris for lambda = -mu, term by term; the artificial viscosity without its switch is MG with
mu = rho0 alpha h c0 / K.
"""
import dataclasses
import re

import numpy as np
import pytest
from pydantic import ValidationError

import broken_plugins
from sphflow.model import registry
from sphflow import testing
from sphflow.plugin import OperatorContext
from sphflow.loop.rhs import Physics, evaluate
from sphflow_std.viscous import artificial, espanol_revenga


# --- every installed plugin conforms ------------------------------------------------------------

def option_sets(kind):
    """(name, options) for every installed plugin of a group: its defaults (where valid) and each
    option set it declares in ``conformance``."""
    return [pytest.param(name, o, id=f"{name}-{o}" if o else name)
            for name in registry.names(kind) for o in testing.report._option_sets(registry.get(kind, name))]


@pytest.mark.parametrize("name,options", option_sets("viscous"))
def test_every_installed_operator_conforms(name, options):
    checks = testing.check_operator(name, options=options)
    assert {c.status for c in checks} <= {"pass", "skip"}
    op = registry.get("viscous", name)
    # what is declared is asserted, in 2D and 3D
    for prop in op.conserves:
        assert [c.status for c in checks if c.name == prop.replace("_", " ")] == ["pass", "pass"], prop


@pytest.mark.parametrize("name", registry.names("kernel"))
def test_every_installed_kernel_conforms(name):
    checks = testing.check_kernel(name)
    assert len({c.dim for c in checks}) == len(registry.get("kernel", name).dims)


def test_each_plugin_is_checked_with_its_defaults_and_the_option_sets_it_declares():
    sets = {name: testing.report._option_sets(registry.get(kind, name))
            for kind, name in (("kernel", "gaussian"), ("viscous", "artificial"), ("boundary", "periodic"))}
    assert sets["gaussian"] == [None]
    assert sets["artificial"] == [None, {"switch": False}]
    assert len(sets["periodic"]) >= 1 and None not in sets["periodic"]  # a period has no default


@pytest.mark.parametrize("name,options", option_sets("integrator"))
def test_every_installed_integrator_conforms(name, options):
    checks = testing.check_integrator(name, options=options)
    lifts = {"stiff stability"} if getattr(registry.get("integrator", name), "lifts_viscous_limit", False) else set()
    assert {c.name for c in checks if c.status == "pass"} == {
        "observed order", "same arrays", "right-hand sides per step", "permute", "restart"} | lifts


@pytest.mark.parametrize("name,options", option_sets("boundary"))
def test_every_installed_boundary_handler_conforms(name, options):
    checks = testing.check_boundary(name, options=options)
    role = registry.get("boundary", name).role
    assert all(c.name.startswith(role + ":") for c in checks)
    needs_viscous = {"wall: no-slip (Couette)", "wall: viscous drag (Couette)"}
    assert {c.name for c in checks if c.status != "pass"} <= needs_viscous


@pytest.mark.parametrize("name,options", [p for p in option_sets("boundary")
                                          if registry.get("boundary", p.values[0]).role == "wall"])
def test_every_wall_handler_conforms_with_a_viscous_term(name, options):
    # the viscous path compiles and keeps the rest; a no-slip handler keeps Couette flow steady; a
    # mirroring one is free slip, which drags towards no velocity (tests/test_walls.py tests it)
    checks = testing.check_boundary(name, options=options, viscous="monaghan_gingold")
    status = {c.name: c.status for c in checks}
    handler = registry.get("boundary", name)
    velocity = handler.viscous_velocity(testing.base.options_of(handler, options))
    assert status["wall: no-slip (Couette)"] == ("pass" if velocity == "extrapolated" else "skip")
    assert status["wall: viscous drag (Couette)"] == ("skip" if velocity in (None, "mirrored") else "pass")


def _loop_without_wall_viscosity(monkeypatch):
    from sphflow.loop.scheme import Scheme

    loop_spec = Scheme.loop_spec
    monkeypatch.setattr(Scheme, "loop_spec",
                        lambda self, dim: dataclasses.replace(loop_spec(self, dim), wall_viscosity=None))


def test_a_loop_that_drops_the_walls_viscous_pairs_fails_the_couette_check(monkeypatch):
    _loop_without_wall_viscosity(monkeypatch)
    checks = testing.boundary_checks("dummy_wall", viscous="morris")
    check = next(c for c in checks if c.name == "wall: no-slip (Couette)")
    assert check.status == "fail" and check.value > 0.5  # 0.76 nu S / dx at the first row


def test_a_loop_that_drops_the_wall_velocity_pairs_fails_the_drag_check(monkeypatch):
    _loop_without_wall_viscosity(monkeypatch)
    checks = testing.boundary_checks("dummy_wall", options={"slip": "wall_velocity"}, viscous="artificial")
    drag = next(c for c in checks if c.name == "wall: viscous drag (Couette)")
    assert drag.status == "fail" and "must be > 0" in drag.detail


def test_a_wall_viscosity_of_the_wrong_sign_fails_the_drag_check(monkeypatch):
    """The drag check's other half: a wall part pushing the fluid away from the wall's velocity."""
    from sphflow.testing import boundaries

    real = boundaries._couette_flow

    def reversed_wall_viscosity(*args):
        rhs, u, y, scale = real(*args)
        rhs.split.acc_wall_viscous[:] *= -1.0
        return rhs, u, y, scale

    monkeypatch.setattr(boundaries, "_couette_flow", reversed_wall_viscosity)
    checks = testing.boundary_checks("dummy_wall", options={"slip": "wall_velocity"}, viscous="artificial")
    drag = next(c for c in checks if c.name == "wall: viscous drag (Couette)")
    assert drag.status == "fail" and drag.value > 0.0


def test_a_handler_written_before_wall_viscosity_keeps_its_no_slip():
    from sphflow.plugin import Boundary

    legacy = Boundary(name="legacy", role="wall", no_slip=lambda opts: opts == "sticky")
    assert legacy.viscous_velocity("sticky") == "extrapolated" and legacy.viscous_velocity("slippery") is None
    assert Boundary(name="none", role="wall").viscous_velocity(None) is None
    with pytest.raises(ValueError, match="wall_viscosity gave 'ghost'"):
        Boundary(name="typo", role="wall", wall_viscosity=lambda opts: "ghost").viscous_velocity(None)
    with pytest.raises(ValueError, match="not both"):  # one would be ignored
        Boundary(name="both", role="wall", wall_viscosity=lambda opts: "wall", no_slip=lambda opts: True)


@pytest.mark.slow
def test_the_periodic_handler_conforms_in_3d():  # 4096 particles and a 27-fold tiling: 13 s warm
    checks = testing.check_boundary("periodic", options={"period": [1.6, 1.6, 1.6]})
    assert {c.dim for c in checks} == {3} and len(checks) == 3


def test_the_kit_names_no_concrete_plugin():
    # a plugin declares its own test needs (``conformance``); only the defaults of a kernel and an
    # equation of state, which every right-hand side needs, are named
    from pathlib import Path

    source = "\n".join(p.read_text() for p in Path(testing.__file__).parent.glob("*.py"))
    named = {name for kind in ("viscous", "integrator", "boundary", "force", "scene", "diagnostic",
                               "density_diffusion") for name in registry.names(kind) if f'"{name}"' in source}
    assert named - {"periodic"} == set()  # "periodic" is also the name of a Boundary role, which the kit tests


# --- deliberately wrong plugins fail, naming the property ----------------------------------------

@pytest.mark.parametrize("integrator,broken", [
    ("EulerClaimingSecond", {"observed order"}),
    ("StageCopies", {"same arrays"}),
    ("KdkForgetsPermute", {"permute"}),
    ("KdkRestartsCold", {"restart"}),
    ("KdkUnderstated", {"right-hand sides per step"}),
    ("RklTwoStages", {"stiff stability"}),
])
def test_broken_integrators_fail_naming_the_property(integrator, broken):
    msg = failure(testing.check_integrator, f"broken_plugins:{integrator}")
    assert failed_properties(msg) == broken


def test_a_first_order_scheme_observes_order_one():
    check = next(c for c in testing.integrator_checks("broken_plugins:EulerClaimingSecond") if c.name == "observed order")
    assert 0.9 < check.value < 1.1


@pytest.mark.parametrize("handler,broken", [
    ("WALL_NO_BODY_FORCE", {"wall: hydrostatic pressure", "wall: momentum exchange"}),
    ("WALL_FLIPPED", {"wall: hydrostatic pressure", "wall: momentum exchange"}),
    ("WALL_ZERO", {"wall: rest", "wall: hydrostatic pressure", "wall: momentum exchange"}),
])
def test_broken_wall_handlers_fail_naming_the_property(handler, broken):
    msg = failure(testing.check_boundary, f"broken_plugins:{handler}")
    assert failed_properties(msg) == broken


def failure(fn, *args, **kwargs) -> str:
    with pytest.raises(AssertionError) as info:
        fn(*args, **kwargs)
    return str(info.value)


def failed_properties(message: str) -> set[str]:
    return set(re.findall(r"^  ([a-z:\- ]+?)(?: \(\dD\))?: fail", message, flags=re.M))


def test_a_sign_flip_breaks_interior_consistency():
    msg = failure(testing.check_operator, "broken_plugins:SIGN_FLIP", dims=(2,))
    assert failed_properties(msg) == {"interior consistency"}
    assert "interior consistency (2D)" in msg and "measured (a, b) = (-0.99" in msg


def test_a_non_antisymmetric_term_breaks_momentum_and_pair_symmetry():
    msg = failure(testing.check_operator, broken_plugins.ASYMMETRIC, dims=(2,))  # the object: target found
    assert failed_properties(msg) == {"linear momentum", "angular momentum", "pair symmetry"}
    assert "'asymmetric'" in msg


def test_claiming_angular_momentum_for_morris_is_caught():
    msg = failure(testing.check_operator, "broken_plugins:OVERCLAIMED", dims=(2,))
    assert failed_properties(msg) == {"angular momentum", "central pair force"}


def test_a_constant_written_for_2d_fails_only_in_3d():
    checks = testing.operator_checks("broken_plugins:WRONG_K_3D", dims=(2, 3))
    assert [str(c).split(":")[0] for c in checks if c.failed] == ["interior consistency (3D)"]
    assert "measured (a, b) = (0.79" in str(next(c for c in checks if c.failed))  # 8/10 of MG


def test_a_nan_for_co_moving_particles_breaks_finite_results():
    msg = failure(testing.check_operator, "broken_plugins:NAN_SWITCH", dims=(2,))
    assert failed_properties(msg) == {"finite results"} and "moving together" in msg
    # it declares no interior limit, and the kit says it skipped that check
    checks = testing.operator_checks("broken_plugins:NAN_SWITCH", dims=(2,))
    assert next(c for c in checks if c.name == "interior consistency").status == "skip"


def test_a_plain_python_pair_is_refused_before_anything_runs():
    msg = failure(testing.check_operator, "broken_plugins:NOT_JITTED")
    assert "numba pair" in msg and "njit(cache=True)" in msg


def test_an_operator_object_outside_any_module_needs_its_target():
    copy = dataclasses.replace(broken_plugins.SIGN_FLIP, name="copy")  # not an attribute of any module
    msg = failure(testing.check_operator, copy, dims=(2,))
    assert "import target" in msg and "target='module:attribute'" in msg
    # with the target of an equivalent object it runs (and fails on the physics, as it should)
    msg = failure(testing.check_operator, copy, dims=(2,), target="broken_plugins:SIGN_FLIP")
    assert failed_properties(msg) == {"interior consistency"}


def test_an_unregistered_target_is_checked_without_registering_it():
    """The kit checks a plugin by its import target before it has an entry point: the checks
    run on it (and find its flaw), and no name appears in the registry."""
    before = registry.names("viscous")
    assert not any("SIGN_FLIP" in name.upper() for name in before)  # the check below is of an unregistered plugin
    checks = testing.operator_checks("broken_plugins:SIGN_FLIP", dims=(2,))
    assert {c.name for c in checks if c.status == "fail"} == {"interior consistency"}
    assert registry.names("viscous") == before


@pytest.mark.parametrize("kernel,broken,dims", [
    ("WRONG_DIMENSION", {"normalisation", "gradient moment"}, {1, 3}),  # the 2D constant is right in 2D
    ("BAD_GRADIENT", {"gradient", "gradient moment"}, {1, 2, 3}),
    ("LEAKY_SUPPORT", {"support", "normalisation", "gradient moment"}, {1, 2, 3}),
    ("NEGATIVE_LOBE", {"positivity"}, {1}),
])
def test_broken_kernels_fail_naming_the_property(kernel, broken, dims):
    msg = failure(testing.check_kernel, f"broken_plugins:{kernel}")
    assert failed_properties(msg) == broken
    assert {int(d) for d in re.findall(r"\((\d)D\): fail", msg)} == dims


def test_report_has_a_verdict_per_plugin_and_property():
    report = testing.conformance_report(operators=["morris", "broken_plugins:SIGN_FLIP"], kernels=["gaussian"])
    assert report["viscous:morris"]["interior consistency"].startswith("pass (2D/3D, worst ")
    assert report["viscous:morris"]["angular momentum"].startswith("skip: not declared")
    assert report["viscous:broken_plugins:SIGN_FLIP"]["interior consistency"].startswith("fail: interior consistency (2D)")
    assert report["kernel:gaussian"]["normalisation"] == "pass (1D/2D/3D)"
    table = testing.format_report(report)
    assert table.splitlines()[0] == "| plugin | property | result |" and "| viscous:morris | linear momentum | pass" in table


# --- Espanol-Revenga ------------------------------------------------------------------------------

def disordered(dim, n_side=7, seed=11, uniform_density=False):
    rng = np.random.default_rng(seed)
    dx = 0.1
    g = (np.arange(n_side) - (n_side - 1) / 2) * dx
    x = np.stack(np.meshgrid(*([g] * dim), indexing="ij"), -1).reshape(-1, dim)
    x = x + rng.uniform(-0.3, 0.3, x.shape) * dx
    rho = np.full(len(x), 1.3) if uniform_density else rng.uniform(0.9, 1.1, len(x))
    m = rho * dx**dim * rng.uniform(0.8, 1.2, len(x))
    return x, rng.normal(size=x.shape), rho, m, dx


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("lam,other", [(1.0, "monaghan_gingold"), (-1.0, "morris")])
def test_espanol_revenga_is_mg_for_lambda_mu_and_morris_for_minus_mu(dim, lam, other):
    x, v, rho, m, dx = disordered(dim)
    phys = Physics(dim=dim, h=4 / 3 * dx, rho0=1.0, c0=5.0, mu=0.37)
    er = evaluate(x, v, rho, m, phys, "gaussian", "espanol_revenga", espanol_revenga.EROptions(lambda_over_mu=lam))
    ref = evaluate(x, v, rho, m, phys, "gaussian", other)
    np.testing.assert_allclose(er.acc_viscous, ref.acc_viscous, rtol=1e-13, atol=1e-13 * np.abs(ref.acc_viscous).max())
    # and the kit derives the limit from the options: (1, 2) for lambda = mu, (1, 0) for lambda = -mu
    checks = testing.check_operator("espanol_revenga", options={"lambda_over_mu": lam}, dims=(dim,))
    assert f"declared (a, b) = (1, {1 + lam:g})" in next(c.detail for c in checks if c.name == "interior consistency")


def test_espanol_revenga_bulk_viscosity_and_stokes_default():
    ctx = OperatorContext(dim=3, h=0.1, mu=0.5, rho0=1.0, c0=1.0)
    by_bulk = espanol_revenga.parameters(ctx, espanol_revenga.EROptions(bulk_over_mu=0.9))
    by_lambda = espanol_revenga.parameters(ctx, espanol_revenga.EROptions(lambda_over_mu=0.9 - 2 / 3))
    np.testing.assert_allclose(by_bulk, by_lambda, rtol=1e-15)
    assert espanol_revenga.interior_limit(ctx, espanol_revenga.EROptions()) == pytest.approx((1.0, 1 / 3))
    # 3D Stokes: the SDPD friction term F[(5mu/3 - zeta) u_ji + 5(zeta + mu/3)(e.u_ji) e], zeta = 0 (PHYSICS.md 1.3)
    prm = espanol_revenga.parameters(ctx, espanol_revenga.EROptions())
    assert prm[0] == pytest.approx(5 * ctx.mu / 3) and prm[1] == pytest.approx(5 * ctx.mu / 3)
    with pytest.raises(ValidationError, match="not both"):
        espanol_revenga.EROptions(lambda_over_mu=1.0, bulk_over_mu=0.0)


# --- Monaghan artificial viscosity ----------------------------------------------------------------

@pytest.mark.parametrize("dim", [2, 3])
def test_artificial_without_switch_is_mg_with_its_equivalent_viscosity(dim):
    x, v, rho, m, dx = disordered(dim, uniform_density=True)
    h, c0, rho0, alpha = 4 / 3 * dx, 7.0, 1.3, 0.08
    nu_eq = artificial.equivalent_nu(alpha, h, c0, dim)
    assert nu_eq == pytest.approx(alpha * h * c0 / (2 * (dim + 2)))
    assert artificial.alpha_for(nu_eq, h, c0, dim) == pytest.approx(alpha)
    av = evaluate(x, v, rho, m, Physics(dim=dim, h=h, rho0=rho0, c0=c0, mu=123.0), "gaussian", "artificial",
                  artificial.ArtificialOptions(alpha=alpha, switch=False))
    mg = evaluate(x, v, rho, m, Physics(dim=dim, h=h, rho0=rho0, c0=c0, mu=rho0 * nu_eq), "gaussian", "monaghan_gingold")
    np.testing.assert_allclose(av.acc_viscous, mg.acc_viscous, rtol=1e-12, atol=1e-12 * np.abs(mg.acc_viscous).max())


def test_artificial_interior_limit_is_declared_only_without_the_switch():
    # alpha unset: nu_eq is the case's nu, so the limit is MG's (1, 2) in the case's mu
    testing.check_operator("artificial", options={"switch": False})
    # alpha given: (mu_eq / mu)(1, 2), checked against the run's own mu
    checks = testing.check_operator("artificial", options={"switch": False, "alpha": 0.3}, dims=(2,))
    mu_eq = testing.operators.RHO0 * artificial.equivalent_nu(0.3, 3 * testing.operators.DX, testing.operators.C0, 2)
    a = mu_eq / testing.operators.MU
    assert f"declared (a, b) = ({a:.4g}, {2 * a:.4g})" in checks[1].detail and checks[1].status == "pass"
    ctx = OperatorContext(dim=2, h=0.1, mu=1.0, rho0=1.0, c0=10.0)
    assert artificial.interior_limit(ctx, artificial.ArtificialOptions()) is None
    assert artificial.interior_limit(ctx, artificial.ArtificialOptions(switch=True, beta=1.0)) is None
    with pytest.raises(ValidationError, match="beta > 0 needs switch"):
        artificial.ArtificialOptions(beta=1.0, switch=False)


def test_artificial_acts_on_approaching_pairs_only_and_repels_them():
    x = np.array([[0.0, 0.0], [0.05, 0.0]])
    phys = Physics(dim=2, h=0.1, rho0=1.0, c0=10.0, mu=0.01)
    for sign in (1.0, -1.0):  # +: receding, -: approaching
        v = np.array([[-sign, 0.0], [sign, 0.0]])
        r = evaluate(x, v, np.ones(2), np.full(2, 0.01), phys, "gaussian", "artificial",
                     artificial.ArtificialOptions(alpha=0.1, beta=2.0))
        if sign > 0:
            assert (r.acc_viscous == 0).all()
        else:
            assert r.acc_viscous[0, 0] < 0 < r.acc_viscous[1, 0]
            assert r.acc_viscous[0, 0] == pytest.approx(-r.acc_viscous[1, 0], rel=1e-14)
