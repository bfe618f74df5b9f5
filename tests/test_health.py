"""The after-step health checks (sphflow/run/health.py): each one stops a state that breaks it, and
none stops a state that does not."""
import numpy as np
import pytest

from sphflow.run.health import Diverged, HealthMonitor, _state_summary


def _state(n=50, seed=0):
    rng = np.random.default_rng(seed)
    return rng.uniform(0, 1, (n, 2)), rng.normal(0, 1, (n, 2)), 1000.0 + rng.uniform(-5, 5, n)


def _monitor(x):
    return HealthMonitor(1000.0, max_density_deviation=0.01, max_extent_growth=2.0, x0=x, dt0=1e-3)


def test_summary_is_the_numpy_expressions():
    x, v, rho = _state()
    finite, dev, extent = _state_summary(x, v, rho, 1000.0)
    assert finite
    assert dev == np.abs(rho / 1000.0 - 1.0).max()
    assert extent == np.ptp(x, axis=0).max()


def test_a_healthy_state_passes():
    x, v, rho = _state()
    _monitor(x).check(x, v, rho, 1e-3)


@pytest.mark.parametrize("field", ["x", "v", "rho"])
def test_a_non_finite_value_stops(field):
    x, v, rho = _state()
    monitor = _monitor(x)
    {"x": x, "v": v, "rho": rho}[field].flat[7] = np.nan
    with pytest.raises(Diverged, match="non-finite state"):
        monitor.check(x, v, rho, 1e-3)


def test_the_density_band_stops():
    x, v, rho = _state()
    monitor = _monitor(x)
    rho[3] = 1011.0
    with pytest.raises(Diverged, match="density band"):
        monitor.check(x, v, rho, 1e-3)


def test_the_extent_stops():
    x, v, rho = _state()
    monitor = _monitor(x)
    x[5, 1] = 3.0  # the cloud was under 1 high, the bound is 2x that
    with pytest.raises(Diverged, match="extent"):
        monitor.check(x, v, rho, 1e-3)


def test_a_collapsed_step_stops():
    x, v, rho = _state()
    with pytest.raises(Diverged, match="time step"):
        _monitor(x).check(x, v, rho, 1e-10)
