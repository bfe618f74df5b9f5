"""The pressure_probe diagnostic on synthetic particle sets."""
import numpy as np
import pydantic
import pytest

from sphflow.plugin import Frame
from sphflow_std.diagnostics.pressure_probe import DIAGNOSTIC as PROBE
from sphflow_std.scenes.lattice import block

RHO0, G, H, DX = 1000.0, 9.81, 0.5, 0.02


def hydrostatic_frame(body_force=True):
    """Water H deep on y > 0, 1 m wide, at p = rho0 g (H - y), with or without gravity recorded."""
    x = block((0.0, 0.0), (50, 25), DX)
    p, rho, zeros = RHO0 * G * (H - x[:, 1]), np.full(len(x), RHO0), np.zeros_like(x)
    acc_body = np.tile([0.0, -G], (len(x), 1)) if body_force else None
    return Frame(t=0.0, dim=2, h=4 * DX / 3, mu=1e-3, rho0=RHO0, c0=20.0, x=x, v=zeros, rho=rho, m=rho * DX**2,
                 p=p, acc=zeros, acc_viscous=zeros, drho=0 * p, acc_body=acc_body)


def probe(points, frame):
    out = PROBE.compute(frame, PROBE.options(points=points))
    return [out[f"pressure_probe_{k}"] for k in range(len(points))]


def test_the_hydrostatic_correction_makes_a_linear_hydrostatic_field_exact_anywhere():
    """sum W (p_f + rho g . (x_k - x_f)) = rho0 g (H - y_k) sum W for p_f = rho0 g (H - y_f),
    whatever the weights: on the floor (a wall surface), inside, and near the surface."""
    floor, inside, corner = probe([[0.5, 0.0], [0.313, 0.217], [0.0, 0.0]], hydrostatic_frame())
    assert floor == pytest.approx(RHO0 * G * H, rel=1e-12)
    assert inside == pytest.approx(RHO0 * G * (H - 0.217), rel=1e-12)
    assert corner == pytest.approx(RHO0 * G * H, rel=1e-12)


def test_without_a_body_force_the_floor_reads_the_neighbours_average():
    """No correction: the Shepard mean of the rows above the floor, below rho0 g H by about a
    row's hydrostatic step (the weighted mean height of the neighbours, between 0.5 and 2.5 dx)."""
    (floor,) = probe([[0.5, 0.0]], hydrostatic_frame(body_force=False))
    deficit = (RHO0 * G * H - floor) / (RHO0 * G * DX)
    assert 0.5 < deficit < 2.5


def test_a_probe_with_no_fluid_within_reach_reads_zero():
    assert probe([[0.5, H + 3 * DX]], hydrostatic_frame()) == [0.0]


def test_probe_points_must_be_finite_and_of_one_length():
    with pytest.raises(pydantic.ValidationError, match="same number of finite coordinates"):
        PROBE.options(points=[[0.1, 0.2], [0.3]])
    with pytest.raises(pydantic.ValidationError, match="same number of finite coordinates"):
        PROBE.options(points=[[0.1, float("nan")]])
    with pytest.raises(ValueError, match="3 coordinates for a 2D case"):
        PROBE.variables(2, PROBE.options(points=[[0.1, 0.2, 0.3]]))
