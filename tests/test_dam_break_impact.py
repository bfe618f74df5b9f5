"""The dam-break impact diagnostic on synthetic records and particle sets (unit tier): the
figures compared with Buchner's record, the sensor and the far wall's pressure force.

The run against the experiment is tests/test_dam_break_impact_run.py.
"""
import numpy as np
import pytest

from sphflow.plugin import Frame, SceneContext
from sphflow_std.diagnostics.dam_break_impact import IMPACT_PROBE, impact_figures
from sphflow_std.scenes.dam_break import IMPACT_DATA_PYSPH, SCENE, impact_reference
from sphflow_std.scenes.lattice import block

H, G, RHO0 = 0.6, 9.81, 1000.0
OPTS = SCENE.options(L=2 * H, column_height=H, tank_length=3.21, tank_height=3 * H)


def hydrostatic_frame(depth, resolution=40, T=4.0):
    """Water at rest, ``depth`` deep, filling the tank's last metre against the far wall, with
    p = rho0 g (depth - y) and the frame's body force g."""
    geo = SCENE.dam_geometry(OPTS, SceneContext(resolution=resolution, rho0=RHO0, nu=1e-6, c0=34.3))
    dx = geo["dx"]
    x = block((3.21 - 1.0, 0.0), (round(1.0 / dx), round(depth / dx)), dx)
    n = len(x)
    gravity = np.tile([0.0, -G], (n, 1))
    return Frame(t=T * np.sqrt(H / G), dim=2, h=4 / 3 * dx, mu=1e-3, rho0=RHO0, c0=34.3, x=x,
                 v=np.zeros_like(x), rho=np.full(n, RHO0), m=np.full(n, RHO0 * dx * dx),
                 p=RHO0 * G * (depth - x[:, 1]), acc=np.zeros_like(x), acc_viscous=np.zeros_like(x),
                 drho=np.zeros(n), acc_body=gravity,
                 scene_data={"dam_geometry": geo, "impact_reference": impact_reference()}), dx


def test_the_figures_of_a_ramp_and_a_plateau():
    T = np.linspace(0.0, 8.0, 801)
    p = np.interp(T, [0.0, 2.0, 2.5, 3.0, 8.0], [0.0, 0.0, 1.0, 0.5, 0.5])
    fig = impact_figures(T, p)
    assert fig["impact_time"] == pytest.approx(2.05, abs=1e-9)  # 0.1 on the ramp 0 -> 1 over T 2 -> 2.5
    assert fig["peak"] == pytest.approx(1.0) and fig["plateau"] == pytest.approx(0.5)


def test_a_record_that_never_reaches_the_level_has_no_figures():
    T = np.linspace(0.0, 8.0, 81)
    assert all(np.isnan(v) for v in impact_figures(T, np.full_like(T, 0.05)).values())


def test_buchners_record_is_the_source_file():
    """First and last rows of TrixiParticles.jl's exp_pressure_sensor_P1.csv (the CSV's stated
    source), 98 points, and the figures the docs quote for it."""
    T, p = impact_reference()
    assert len(T) == 98 and (T[0], p[0]) == (2.02512, -0.01792) and (T[-1], p[-1]) == (7.29946, 0.41565)
    fig = impact_figures(T, p)
    assert fig["impact_time"] == pytest.approx(2.4784, abs=1e-4) and fig["peak"] == 0.68698
    assert fig["plateau"] == pytest.approx(0.5425, abs=1e-4)


def test_the_two_digitisations_of_buchners_record_agree():
    """PySPH's (its first and last rows as in db_exp_data.py, 86 points, sorted by T) gives the
    same figures as TrixiParticles.jl's within 0.004 in T and 0.004 in p / (rho g H); its sensor
    noise before the surge (up to 0.16 at T = 0.55) lies before EARLIEST_IMPACT."""
    T, p = impact_reference(IMPACT_DATA_PYSPH)
    assert len(T) == 86 and (T[0], p[0]) == (0.055, 0.0) and (T[-1], p[-1]) == (7.36, 0.449)
    assert p[T < 1.68].max() == 0.1629
    ours, theirs = impact_figures(*impact_reference()), impact_figures(T, p)
    assert abs(ours["impact_time"] - theirs["impact_time"]) < 0.004
    assert abs(ours["peak"] - theirs["peak"]) < 0.005 and abs(ours["plateau"] - theirs["plateau"]) < 0.001


def test_the_sensor_reads_the_hydrostatic_pressure_on_the_far_wall():
    frame, dx = hydrostatic_frame(depth=0.3)
    out = IMPACT_PROBE.compute(frame, IMPACT_PROBE.options())
    assert out["impact_pressure"] == pytest.approx((0.3 - 0.16) / H, rel=1e-9)  # Buchner's P1 at 160 mm
    assert out["impact_time"] == pytest.approx(4.0)
    assert out["impact_pressure_reference"] == pytest.approx(np.interp(4.0, *impact_reference()))
    before = IMPACT_PROBE.compute(hydrostatic_frame(depth=0.3, T=2.0)[0], IMPACT_PROBE.options())
    assert np.isnan(before["impact_pressure_reference"]), "no reference before Buchner's record starts (T = 2.025)"


def test_the_far_wall_force_is_the_hydrostatic_thrust():
    """rho0 g d^2 / 2 per metre, less the linear extrapolation above the surface: the points
    within 2h above it read rho0 g (d - y) < 0 (the wall handler's own value there), which takes
    about rho0 g (2h)^2 / 2 off; the midpoint rule at dx adds at most rho0 g dx^2 / 8."""
    for depth in (0.3, 0.45):
        frame, dx = hydrostatic_frame(depth)
        force = IMPACT_PROBE.compute(frame, IMPACT_PROBE.options())["far_wall_force"] * H**2
        h = 4 / 3 * dx
        assert depth**2 / 2 - (2 * h) ** 2 / 2 - dx**2 <= force <= depth**2 / 2
        assert force == pytest.approx(depth**2 / 2, rel=0.04)
