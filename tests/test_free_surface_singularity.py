"""The free-surface singularity (issue 5, PHYSICS.md 4.4, 5, 6), at CI size: t = 0 evaluations only.

Where n.D.n != 0 (the stretching square) the viscous term at the surface grows like 1/h for MG
and Morris alike; on the rotating patch (n.D.n = 0) the normal component does not grow, and
Morris's tangential one does (its spurious rim drag).
"""
from pathlib import Path

import numpy as np
import pytest
import typer
from typer.testing import CliRunner

from sphflow.analysis.profiles import continuous_profiles, discrete_profiles
from sphflow.analysis.surface import surface_tensors
from sphflow.cli.analysis import profile

CASES = Path(__file__).resolve().parents[1] / "cases"
SQUARE, PATCH = CASES / "stretch.yaml", CASES / "rotating_patch.yaml"
MU, H = 0.05, 0.01  # stretch.yaml: mu = rho0 nu; h of the continuous checks (3h << L/2)
TOP_ROW = 0.375  # d/h of the top particle row: d = dx/2, h = 4/3 dx


@pytest.fixture(scope="module")
def square():
    return discrete_profiles(SQUARE, [20, 40, 80])


@pytest.fixture(scope="module")
def patch():
    """The ring layout: mirror-symmetric about the x-axis."""
    return discrete_profiles(PATCH, [25, 50, 100], overrides={"scene.layout": "rings"})


@pytest.fixture(scope="module")
def patch_lattice():
    """The case's lattice layout: the axis line y = -dx/2 is no symmetry line."""
    return discrete_profiles(PATCH, [25, 50, 100], overrides={"scene.layout": "lattice"})


def test_square_surface_value_grows_like_one_over_h(square):
    """The lattice scales with h (h/dx fixed) and u is linear, so h a_visc at the top particle is
    the same sum at every resolution: the slope is -1 to what separates the resolutions' sums,
    their relative spread (< 1e-8, next test) over ln(80/20). Measured -1 + 3e-15 (MG), -1 + 4e-16
    (Morris); a 1/h^0.99 growth fails."""
    slopes = square.slope.sel(component="normal")
    assert np.all(np.abs(slopes + 1.0) <= 1e-8), slopes.values


def test_square_h_scaled_surface_value_is_resolution_independent(square):
    # the lattice is self-similar in h, so only round-off separates the resolutions; the pair
    # loop drops pairs at exactly the cut-off (4 dx = 3h, where the renormalised Gaussian's W'
    # jumps by 6 C exp(-9)) whatever the rounding of their positions
    hs = square.h_surface.sel(component="normal")
    # (measured spread 2e-15 relative; the values themselves are a regression guard in
    # test_regression_pinned.py)
    assert np.all(hs.std("h") / hs.mean("h") < 1e-8), hs.values


@pytest.mark.parametrize("h_over_dx", [None, 1.33334])  # the case's 4/3; every 4 dx pair inside
def test_square_interior_is_zero(square, h_over_dx):
    tolerance = 1e-12  # a linear field: the interior sums cancel to round-off
    ds = square if h_over_dx is None else discrete_profiles(
        SQUARE, [20, 40, 80], overrides={"discretization.h_over_dx": h_over_dx})
    for k, h in enumerate(ds.h.values):
        row = ds.isel(h=k)
        interior = np.abs(row.s_particle) < 0.5 - 3 * h
        bulk = np.abs(row.div_V_discrete.sel(component="normal").where(interior)).max("row")
        assert np.all(bulk <= tolerance * np.abs(row.surface.sel(component="normal"))), (h, bulk.values)


def test_patch_normal_component_is_zero_by_symmetry(patch):
    # the rings are mirror-symmetric about the x-axis and u = omega(r)(-y, x) is odd under that
    # mirror, so the radial viscous force on the axis is zero to roundoff: no slope to fit
    normal = np.abs(patch.surface.sel(component="normal"))
    assert np.all(normal <= 1e-10 * np.abs(patch.surface.sel(component="tangential")))
    assert patch.slope.sel(component="normal").isnull().all()


def local_slopes(ds, viscous, component):
    """d log|surface| / d log h between successive resolutions, coarse to fine."""
    surface = np.abs(ds.surface.sel(viscous=viscous, component=component).values)
    return np.diff(np.log(surface)) / np.diff(np.log(ds.h.values))


def assert_converges_to(slopes, limit):
    """The patch is not self-similar in h (the rim's curvature is fixed, h/R falls), so the slope
    has a discretisation error: its distance to the limit must fall at about first order. Over
    R/dx = 25-50-100-200 every such distance measured here fell by 1.58-2.42 per doubling (MG
    normal on the lattice the slowest), so the bound is a factor 1.5 at the finest pair, and the
    finest slope must be nearer the limit than the coarser one."""
    coarse, fine = np.abs(np.asarray(slopes) - limit)
    assert fine < coarse / 1.5, (slopes, limit)


def test_patch_normal_component_falls_like_h_on_the_lattice(patch_lattice):
    """On the lattice the axis line sits dx/2 off the symmetry line, an O(h) asymmetry: the normal
    value falls like h instead of growing. Local slopes measured: MG +1.0050, +1.0031 (+1.0017
    at 100-200), Morris +0.9923, +0.9968 (+0.9986)."""
    for viscous in ("monaghan_gingold", "morris"):
        assert_converges_to(local_slopes(patch_lattice, viscous, "normal"), 1.0)


def test_patch_mg_surface_value_does_not_grow(patch, patch_lattice):
    """MG's tangential value on the rim tends to a constant (slope 0): local slopes measured
    -0.0111, -0.0050 (rings; -0.0024 at 100-200) and -0.0238, -0.0113 (lattice; -0.0055)."""
    for ds in (patch, patch_lattice):
        assert_converges_to(local_slopes(ds, "monaghan_gingold", "tangential"), 0.0)


def test_patch_morris_tangential_drag_grows_like_one_over_h(patch, patch_lattice):
    """PHYSICS.md 4.4: Morris's rim term mu N_n omega(R), a finding rather than a failure. Local
    slopes measured -1.0498, -1.0246 (rings; -1.0123 at 100-200) and -1.0577, -1.0286 (lattice;
    -1.0143): first order towards -1."""
    for ds in (patch, patch_lattice):
        assert_converges_to(local_slopes(ds, "morris", "tangential"), -1.0)
    omega_R, hN_y = 0.256198, float(surface_tensors("gaussian", 2, [TOP_ROW]).hN_n[0])
    finest = patch.h_surface.sel(viscous="morris", component="tangential").isel(h=-1)
    # h-scaled value -0.2407, -0.2492, -0.2535 at R/dx 25, 50, 100 (-0.2556 at 200) against the
    # leading-order hN_y omega(R) = -0.2513 of the surface tensors. Open: the values converge at
    # first order to about -0.2577 (Richardson from 100 and 200), 2.5% beyond the estimate, so
    # this 2% holds at R/dx = 100 and would not at 200; what the next-order term is, is not derived
    assert finest == pytest.approx(hN_y * omega_R, rel=0.02)


@pytest.fixture(scope="module")
def near_top():
    """The continuous operators near the top edge, far from the corners (3h = 0.03 << L/2)."""
    d_over_h = np.array([0.0, 0.1, TOP_ROW, 1.0, 2.0])
    return d_over_h, continuous_profiles("gaussian", H, 0.5 - d_over_h * H, mu=MU)


def test_continuous_quadrature_is_converged(near_top):
    assert near_top[1].attrs["quadrature_change_on_doubling"] < 1e-12


def test_continuous_form_matches_the_surface_tensors(near_top):
    """u is linear, so the expansion of PHYSICS.md 6 is exact: h<div V>_y/(mu A0) = h(F_yxx - F_yyy)
    for MG and -hN_y for Morris. Both sides are quadratures converged to 1e-10 or better, so
    they must agree to 1e-8 (relative to the surface value)."""
    d_over_h, ds = near_top
    tensors = surface_tensors("gaussian", 2, d_over_h)
    scaled = ds.div_V_continuous.isel(h=0) * H / MU
    mg, morris = scaled.sel(viscous="monaghan_gingold"), scaled.sel(viscous="morris")
    np.testing.assert_allclose(mg, tensors.hF_ntt - tensors.hF_nnn, rtol=0, atol=1e-8)
    np.testing.assert_allclose(morris, -tensors.hN_n, rtol=0, atol=1e-8)


def test_continuous_form_vanishes_beyond_the_support():
    ds = continuous_profiles("gaussian", H, [0.0, 0.5 - 3.0 * H], mu=MU)
    assert np.abs(ds.div_V_continuous).max() * H / MU < 1e-12


def test_cli_writes_dataset_and_figure_and_rejects_bad_input(tmp_path):
    app = typer.Typer()
    app.command()(profile)
    runner = CliRunner()
    out, png = tmp_path / "p.nc", tmp_path / "p.png"
    ok = runner.invoke(app, [str(SQUARE), "--resolution", "10", "--resolution", "20", "--out", str(out),
                             "--plot", str(png)])
    assert ok.exit_code == 0, ok.output
    assert out.exists() and png.exists() and not list(tmp_path.glob("*.part"))
    for args in ([str(tmp_path / "missing.yaml")], [str(SQUARE), "--resolution", "0"]):
        bad = runner.invoke(app, [*args, "--out", str(tmp_path / "bad.nc")])
        assert bad.exit_code == 2 and "error:" in bad.output and not (tmp_path / "bad.nc").exists()
