"""Each integrator's reach along the negative real axis (the viscous term is a damping), which
its declared viscous_number rests on: kick_drift_kick z < 1 (derived in its docstring), rk4
z < 2.785 (|1 - z + z^2/2 - z^3/6 + z^4/24| = 1 at z = 2.7853)."""
import numpy as np
import pytest

from sphflow.model import registry

REACH = {"rk4": 2.7853, "kick_drift_kick": 1.0}


def growth(name: str, z: float, steps: int = 3000) -> float:
    """|v| after ``steps`` steps of dv/dt = -v with dt = z, from |v| = 1."""
    plugin = registry.get("integrator", name)
    integrator = plugin(1, 1, plugin.options())
    x, v, rho = np.zeros((1, 1)), np.ones((1, 1)), np.ones(1)

    def rhs(t, x, v, rho):
        return -v.copy(), np.zeros(1)

    for _ in range(steps):
        integrator.step(0.0, z, x, v, rho, rhs)
    return float(abs(v[0, 0]))


@pytest.mark.parametrize("name", sorted(REACH))
def test_stable_just_inside_the_reach_and_unstable_just_outside(name):
    assert growth(name, 0.99 * REACH[name]) < 1.0
    assert growth(name, 1.01 * REACH[name]) > 1.0


@pytest.mark.parametrize("name", sorted(REACH))
def test_the_declared_viscous_number_keeps_the_same_share_of_the_reach(name):
    """0.125 for rk4 is the classic bound; the others keep its share of their own reach."""
    share = registry.get("integrator", name).viscous_number / REACH[name]
    assert share == pytest.approx(0.125 / REACH["rk4"], rel=0.01)


def test_kick_drift_kick_runs_where_the_viscous_limit_sets_dt(tmp_path):
    """The stretching square at L/dx = 80, where dt is viscous-limited: with its own viscous number
    kick_drift_kick runs; with RK4's 0.125 it diverged within 45 steps (z = lambda dt > 1)."""
    from pathlib import Path

    from support import sphflow

    case = Path(__file__).resolve().parents[1] / "cases" / "stretch.yaml"
    args = ("run", case, "--set", "time.integrator=kick_drift_kick", "--set", "time.t_end=0.04",
            "--set", "output.every=0.02", "--out", tmp_path)
    assert sphflow(*args).returncode == 0
    unstable = sphflow(*args, "--set", "time.viscous_number=0.125", "--set", "name=rk4_bound")
    assert unstable.returncode == 3 and "diverged" in unstable.stderr
