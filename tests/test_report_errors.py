"""`sphflow report` tabulates every recorded variable its diagnostic marked as the error against an
independent reference (``Variable.error_of``), and only those: here the ``velocity_error``
diagnostic's L2 error against the exact Poiseuille start-up series, on a two-resolution sweep.
The expected values are read from the run datasets themselves: what is checked is that the report
shows what the runs recorded, and the order it computes from them."""
import math
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from sphflow.sweep.report import _markdown, make_report
from sphflow.sweep.figures import panels
from sphflow.sweep.summary import summarise
from sphflow.sweep.combine import combine
from support import small_sweep

T_END = 0.1


@pytest.fixture(scope="module")
def sweep(tmp_path_factory):
    return small_sweep(tmp_path_factory.mktemp("report_errors"), "cases/poiseuille.yaml",
                       f"set: {{time.t_end: {T_END}}}\ngrid:\n  discretization.resolution: [15, 20]\n")


def _last_recorded(out: Path, manifest) -> dict[int, float]:
    """velocity_error_l2 at each run's last recorded time, by resolution, from its own dataset."""
    last = {}
    for record in manifest.runs.values():
        with xr.open_dataset(out / "runs" / f"{record.id}.nc") as ds:
            assert float(ds.time[-1]) == pytest.approx(T_END)
            last[record.values["discretization.resolution"]] = float(ds.velocity_error_l2[-1])
    return last


def _table_with(text: str, column: str) -> list[dict[str, str]]:
    """The rows of the markdown table whose header has ``column``, as {header: cell}."""
    for block in text.split("\n\n"):
        lines = block.strip().splitlines()
        if lines and lines[0].startswith("|") and column in lines[0]:
            header = [c.strip() for c in lines[0].strip("|").split("|")]
            return [dict(zip(header, (c.strip() for c in line.strip("|").split("|")))) for line in lines[2:]]
    raise AssertionError(f"no table with column {column!r}")


def test_the_report_shows_the_l2_error_each_run_recorded_at_its_last_time_and_its_order(sweep):
    out, manifest = sweep
    last = _last_recorded(out, manifest)
    make_report(out)
    text = (out / "report.md").read_text()
    rows = _table_with(text, "velocity_error_l2 (end)")
    assert {int(row["resolution"]): row["velocity_error_l2 (end)"] for row in rows} == {
        r: format(e, "+.3e") for r, e in last.items()}
    expected_order = -math.log(last[20] / last[15]) / math.log(20 / 15)
    (order_row,) = _table_with(text, "order of velocity_error_l2 (end)")
    assert order_row["order of velocity_error_l2 (end)"] == format(expected_order, ".2f")

    with xr.open_dataset(out / "sweep.nc") as ds:
        (formulation,) = summarise(ds.load())
    np.testing.assert_array_equal(formulation.recorded["velocity_error_l2"].end, [last[15], last[20]])
    assert formulation.order(formulation.recorded["velocity_error_l2"].end) == pytest.approx(expected_order, rel=1e-12)
    assert "velocity_error_l2 (end)" in [title for title, _, _ in panels([formulation])]


def test_a_variable_without_the_mark_is_not_reported(sweep):
    out, _ = sweep
    with xr.open_dataset(combine(out)) as ds:
        ds = ds.load()
    unmarked = {k: v for k, v in ds.velocity_error_l2.attrs.items() if k != "error_of"}
    without = ds.velocity_error_l2.copy()
    without.attrs = unmarked
    ds["copy_with_the_mark"], ds["copy_without_the_mark"] = ds.velocity_error_l2.copy(), without
    (formulation,) = summarise(ds)
    assert "copy_with_the_mark" in formulation.recorded  # the same values are reported when marked
    assert "copy_without_the_mark" not in formulation.recorded
    assert "kinetic_energy" not in formulation.recorded  # recorded by the run, not an error
    text = _markdown([formulation], "sweep.yaml")
    assert "copy_with_the_mark" in text and "copy_without_the_mark" not in text


def test_a_sweep_of_wall_runs_with_snapshots_combines_and_reports_their_pressure_error(tmp_path):
    """Runs of different resolutions hold snapshots and particle-set flags of different sizes:
    the combined sweep leaves every per-particle variable in the runs (it once tried to align
    them and failed) and keeps the marked errors, here the tank's pressure_error."""
    out, manifest = small_sweep(tmp_path, "cases/hydrostatic_tank.yaml",
                                "set: {time.t_end: 0.02, output.every: 0.01}\ngrid:\n  discretization.resolution: [10, 20]\n")
    combine(out)
    with xr.open_dataset(out / "sweep.nc") as ds:
        assert "particle" not in ds.dims and "pressure_error_max" in ds
        assert ds.pressure_error_max.attrs["error_of"] == "the scene's exact pressure field"
    make_report(out)
    assert _table_with((out / "report.md").read_text(), "pressure_error_max (end)")
