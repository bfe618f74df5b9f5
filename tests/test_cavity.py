"""The lid-driven cavity at Re = 100 against Ghia, Ghia & Shin (1982), tables I and II.

The SPH centreline velocities (linear MLS samples of the particles, averaged over the
snapshots of t = 10-20 s, centrelines.ghia_deviation) are compared with the table's 15
interior points per line. Measured RMS / largest deviation per lid speed (docs/validation/cavity.md):

    L/dx      MG table I       MG table II      Morris table I   Morris table II
    20        0.0290 / 0.070   0.0139 / 0.030   0.0375 / 0.086   0.0217 / 0.035
    30        0.0109 / 0.025   0.0070 / 0.014   0.0144 / 0.031   0.0122 / 0.017
    40        0.0048 / 0.008   0.0069 / 0.010

so the deviation falls with resolution (table I: order 2.4 and 2.9; table II: 1.7, then level
at 0.007, see the docs). The spread of the time average (a window of 15-20 s instead of 10-20 s
moves the RMS by up to 0.007 at L/dx = 20 and 0.002 at 40) sets the bounds. The Re = 1000 run
is a regression guard (test_regression_pinned.py): at the resolutions affordable it is too
coarse to validate anything.
"""
import numpy as np
import pytest
import xarray as xr
from scipy.interpolate import CubicSpline

from sphflow.plugin import Frame
from sphflow_std.diagnostics.ghia_deviation import DIAGNOSTIC as GHIA
from sphflow_std.scenes import ghia
from sphflow_std.scenes.centrelines import ghia_deviation
from support import lattice, sphflow
from test_walls import refused

CASE = "cases/cavity.yaml"


def deviation(tmp_path, viscous, resolution, *sets):
    res = sphflow("run", CASE, "--out", tmp_path, "--set", f"physics.viscous={viscous}",
                  "--set", f"discretization.resolution={resolution}", "--set", "output.snapshot_every=1.0",
                  *[a for s in sets for a in ("--set", s)], timeout=3600)
    assert res.returncode == 0, res.stderr
    with xr.open_dataset(res.stdout.strip().splitlines()[-1]) as ds:
        assert ds.attrs["status"] == "completed"
        return ghia_deviation(ds, since=10.0)


@pytest.mark.validation
def test_re100_centrelines_converge_to_ghia(tmp_path):
    """MG at L/dx = 20 and 30 (13 s and 48 s on a quiet core): the deviation from Ghia's table I
    falls at order 2.4 (0.0290 -> 0.0109 RMS); the 15-20 s window moves the RMS by up to 0.007
    at L/dx = 20 and 0.002-0.003 at 30, which could bring the order measured from one window
    down to 1.1, so the bound is order 1. Table II (0.0139 -> 0.0070, order 1.7) has a change of
    the same size as the averaging spread, so only its fall is asserted."""
    coarse, fine = (deviation(tmp_path / str(r), "monaghan_gingold", r) for r in (20, 30))
    order = np.log(coarse["table_I_rms"] / fine["table_I_rms"]) / np.log(30 / 20)
    assert order > 1.0, (coarse, fine)
    assert fine["table_II_rms"] < coarse["table_II_rms"], (coarse, fine)


@pytest.mark.slow
def test_re100_centrelines_at_the_report_resolution(tmp_path):
    """L/dx = 40 (103 s): RMS 0.0048 / 0.0069 (tables I / II), largest 0.0083 / 0.0102; the
    bounds are those values with the averaging spread at 40 (0.002) added and rounded up."""
    d = deviation(tmp_path, "monaghan_gingold", 40)
    assert d["table_I_rms"] < 0.007 and d["table_II_rms"] < 0.009
    assert d["table_I_max"] < 0.011 and d["table_II_max"] < 0.013


def test_cavity_without_a_wall_handler_is_refused(tmp_path):
    err = refused(tmp_path, CASE, "physics.boundaries=[]")
    assert "has walls (wall, lid)" in err and "dummy_wall" in err


def ghia_frame(offset, n=80):
    """A unit cavity's fluid lattice carrying u = U (I(y) + offset), v = U II(x), I and II cubic
    splines through Ghia's tables at Re = 100, with lid speed U = 2."""
    tables, U, dx = ghia.load(100), 2.0, 1.0 / n
    x = lattice(n, dx, 2) + 0.5  # cell centres of the unit square
    table_I, table_II = (CubicSpline(t.coordinate, t.velocity) for t in tables)
    v = U * np.column_stack([table_I(x[:, 1]) + offset, table_II(x[:, 0])])
    zeros, rho = np.zeros_like(x), np.ones(len(x))
    return Frame(t=0.0, dim=2, h=4 * dx / 3, mu=0.01, rho0=1.0, c0=10.0, x=x, v=v, rho=rho, m=rho * dx * dx,
                 p=rho * 0, acc=zeros, acc_viscous=zeros, drho=rho * 0, reference={"L": 1.0, "U": U, "reynolds": 100.0},
                 scene_data={"ghia_tables": tables})


def test_the_ghia_diagnostic_samples_the_tables_points():
    """A field equal to Ghia's profiles deviates by the linear fit's curvature error only; a
    shift of 0.02 lid speeds along u shows as 0.02 in table I and leaves table II alone."""
    exact = GHIA.compute(ghia_frame(0.0), GHIA.options())
    shifted = GHIA.compute(ghia_frame(0.02), GHIA.options())
    assert exact["ghia_table_I_rms"] < 0.004 and exact["ghia_table_II_rms"] < 0.004
    assert shifted["ghia_table_I_rms"] == pytest.approx(0.02, abs=0.004)
    assert shifted["ghia_table_II_rms"] == pytest.approx(exact["ghia_table_II_rms"], abs=1e-12)
    assert set(GHIA.variables(2, GHIA.options())) == set(exact)


def test_a_reynolds_number_without_a_ghia_table_is_refused(tmp_path):
    err = refused(tmp_path, CASE, "fluid.nu=0.0025")
    assert "ghia_deviation" in err and "Re = 400" in err
