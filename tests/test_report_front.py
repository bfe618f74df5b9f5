"""`sphflow report`'s time-to-accuracy front: for each target of the largest |gap| over time and each
formulation, the cheapest run within it (gap = the reference diagnostic's kinetic_energy_error).

The unit tests build a combined sweep dataset by hand, so the right run per target is known in
advance; the validation test runs a tiny real sweep and checks the CSV against the run datasets."""
import csv
import io
import math

import numpy as np
import pytest
import xarray as xr

from sphflow.errors import CaseError
from sphflow.sweep.figures import panels
from sphflow.sweep.report import FRONT_COLUMNS, front_csv, make_report
from sphflow.sweep.summary import GAP, TARGETS, accuracy_of, plotted, summarise, time_to_accuracy
from support import small_sweep

RESOLUTIONS = [10, 20, 40]
TIME = [0.0, 0.5, 1.0]


def _sweep(gaps: dict[str, list[list[float]]], status: dict[str, list[str]] | None = None) -> xr.Dataset:
    """A combined sweep over (viscous, resolution): gaps[viscous][i] is run i's gap over TIME;
    each run costs n_particles = resolution^2 times rhs_evaluations = 10 resolution. A key zipped
    with the resolution (dx_label) and one zipped with viscous (kernel) ride along."""
    names = list(gaps)
    shape = (len(names), len(RESOLUTIONS))
    r = np.array(RESOLUTIONS, dtype=float)
    status = status or {}
    coords = {
        "viscous": ("viscous", names, {"sweep_key": "physics.viscous"}),
        "kernel": ("viscous", ["gaussian"] * len(names), {"sweep_key": "kernel.name"}),
        "resolution": ("resolution", RESOLUTIONS, {"sweep_key": "discretization.resolution"}),
        "dx_label": ("resolution", [f"dx{x}" for x in RESOLUTIONS], {"sweep_key": "scene.dx_label"}),
        "time": ("time", TIME),
    }
    error = np.array([gaps[name] for name in names], dtype=float)
    variables = {
        "status": (("viscous", "resolution"),
                   np.array([status.get(name, ["completed"] * 3) for name in names], dtype=object)),
        "run_id": (("viscous", "resolution"),
                   np.array([[f"{n}{x}" for x in RESOLUTIONS] for n in names], dtype=object)),
        "wall_time_s": (("viscous", "resolution"), np.broadcast_to(r / 10, shape).copy()),
        "rhs_evaluations": (("viscous", "resolution"), np.broadcast_to(10 * r, shape).copy()),
        "n_particles": (("viscous", "resolution"), np.broadcast_to(r**2, shape).copy()),
        "kinetic_energy": (("viscous", "resolution", "time"), 1.0 + error),
        GAP: (("viscous", "resolution", "time"), error, {"error_of": "the exact solution", "long_name": "gap"}),
    }
    return xr.Dataset(variables, coords)


def _rows(gaps, status=None):
    return {(row.target, row.formulation): row for row in time_to_accuracy(summarise(_sweep(gaps, status)))}


def test_the_cheapest_run_within_each_target_is_chosen_by_its_largest_gap_over_time():
    rows = _rows({"mg": [[0.0, -0.12, 0.03], [0.0, 0.04, -0.02], [0.0, -0.015, 0.001]]})
    label = "viscous=mg, kernel=gaussian"
    assert {f for _, f in rows} == {label}  # the keys zipped with the resolution are not a formulation
    # the coarsest run ends within 3% but strayed 12% on the way: it meets no target
    assert [rows[t, label].run for t in TARGETS] == ["mg20", "mg20", "mg40", ""]
    chosen = rows[0.05, label]
    assert (chosen.max_abs_gap, chosen.wall_time_s, chosen.resolution) == (0.04, 2.0, 20)
    assert chosen.particle_rhs == 20**2 * 200


def test_a_target_no_run_meets_gets_an_empty_run_and_nan():
    none = _rows({"morris": [[0.0, 0.5, 1.2], [0.0, 0.4, 1.1], [0.0, 0.3, 1.0]]})
    for target in TARGETS:
        row = none[target, "viscous=morris, kernel=gaussian"]
        assert row.run == "" and all(math.isnan(x) for x in (row.max_abs_gap, row.wall_time_s, row.particle_rhs))


def test_runs_that_did_not_complete_are_not_candidates_and_a_missing_frame_is_skipped():
    """The cheapest run diverged (its small gap is over a part of the time only); the next one
    missed a frame (NaN in the combined dataset): its gap is the largest over what it recorded."""
    rows = _rows({"mg": [[0.0, 0.001, 0.001], [0.0, np.nan, 0.008], [0.0, 0.001, 0.002]]},
                 {"mg": ["diverged", "completed", "completed"]})
    label = "viscous=mg, kernel=gaussian"
    assert [rows[t, label].run for t in TARGETS] == ["mg20", "mg20", "mg20", "mg20"]
    assert rows[0.01, label].max_abs_gap == 0.008


def test_each_formulation_gets_its_own_row_per_target_and_the_csv_has_exactly_the_columns():
    front = time_to_accuracy(summarise(_sweep({"mg": [[0.0, 0.2, 0.2], [0.0, 0.03, 0.03], [0.0, 0.005, 0.005]],
                                               "morris": [[0.0, 0.09, 0.09], [0.0, 0.5, 0.5], [0.0, 0.5, 0.5]]})))
    table = list(csv.DictReader(io.StringIO(front_csv(front))))
    assert tuple(table[0]) == FRONT_COLUMNS and len(table) == 2 * len(TARGETS)
    by = {(row["target"], row["formulation"]): row for row in table}
    assert by["0.1", "viscous=morris, kernel=gaussian"]["run"] == "morris10"  # cheaper than MG's first within 10%
    assert by["0.1", "viscous=mg, kernel=gaussian"]["run"] == "mg20"
    assert by["0.02", "viscous=morris, kernel=gaussian"]["run"] == ""
    assert by["0.02", "viscous=morris, kernel=gaussian"]["particle_rhs"] == "nan"
    assert float(by["0.01", "viscous=mg, kernel=gaussian"]["max_abs_gap"]) == 0.005
    assert by["0.01", "viscous=mg, kernel=gaussian"]["particle_rhs"] == str(40**2 * 400)


def test_without_a_recorded_gap_there_is_no_front():
    ds = _sweep({"mg": [[0.0, 0.1, 0.1]] * 3})
    assert time_to_accuracy(summarise(ds.drop_vars(GAP))) == []
    ds[GAP].attrs = {}  # recorded, but not marked as the error against a reference
    assert time_to_accuracy(summarise(ds)) == []


@pytest.mark.validation
def test_a_real_sweep_writes_the_front_its_runs_support(tmp_path):
    """The stretching square at L/dx 10 and 20 to t A0 = 0.2, MG and Morris (4 runs, about 30 s
    on one core): each chosen run is within its target, no cheaper run of its formulation is,
    and the CSV's numbers are the run datasets' own."""
    out, manifest = small_sweep(tmp_path, "cases/stretch.yaml",
                                "set: {time.t_end: 0.2, output.every: 0.05}\ngrid:\n"
                                "  physics.viscous: [monaghan_gingold, morris]\n"
                                "  discretization.resolution: [10, 20]\n")
    make_report(out)
    with open(out / "time_to_accuracy.csv", newline="") as fh:
        table = list(csv.DictReader(fh))
    assert tuple(table[0]) == FRONT_COLUMNS and len(table) == 2 * len(TARGETS)
    runs = {}
    for record in manifest.runs.values():
        with xr.open_dataset(out / "runs" / f"{record.id}.nc") as ds:
            runs[record.id] = (f"viscous={record.values['physics.viscous']}", float(np.abs(ds[GAP]).max()),
                               ds.attrs["n_particles"] * ds.attrs["rhs_evaluations"], ds.attrs["wall_time_s"])
    contested = 0  # rows where more than one run of the formulation is within the target
    for row in table:
        target = float(row["target"])
        within = [(cost, rid) for rid, (label, gap, cost, _) in runs.items()
                  if label == row["formulation"] and gap <= target]
        if not row["run"]:
            assert not within and row["max_abs_gap"] == row["particle_rhs"] == "nan"
            continue
        label, gap, cost, wall = runs[row["run"]]
        assert label == row["formulation"] and float(row["max_abs_gap"]) == gap <= target
        assert int(row["particle_rhs"]) == cost and float(row["wall_time_s"]) == wall
        assert min(within)[0] == cost  # no cheaper run of the formulation is within the target
        contested += len(within) > 1
    assert contested  # MG ends 0.6% off at L/dx 10 and 2.6% at 20: within 10% and 5% both are
    assert {row["run"] != "" for row in table} == {True, False}  # the sweep meets some targets and misses others
    assert "## Time to accuracy" in (out / "report.md").read_text() and (out / "time_to_accuracy.png").stat().st_size


def test_formulation_labels_read_plugin_choices_and_floats_plainly():
    ds = _sweep({'{"name": "antuono", "delta": 0.1}': [[0.0, 0.1, 0.1]] * 3, "null": [[0.0, 0.1, 0.1]] * 3})
    ds = ds.drop_vars("kernel").assign_coords(h_over_dx=("viscous", [4 / 3, 2.0],
                                                         {"sweep_key": "discretization.h_over_dx"}))
    labels = [f.label for f in summarise(ds)]
    assert labels == ["viscous=antuono(delta=0.1), h_over_dx=1.33333", "viscous=null, h_over_dx=2"]


def _with_front_error(ds: xr.Dataset, errors: list[list[float]]) -> xr.Dataset:
    """ds with a second marked error, front_error (one formulation), compared over part of the
    time only: NaN at the first and last times, as surge_front_error is before T = 1 and once
    the experiments' front passes the far wall."""
    values = np.array([errors], dtype=float)
    return ds.assign(front_error=(("viscous", "resolution", "time"), values,
                                  {"error_of": "the measured fronts", "long_name": "front error"}))


def test_a_named_accuracy_measure_chooses_the_runs_by_its_largest_value_over_time():
    """--accuracy front_error: the front is over front_error's largest |value| (the kinetic-energy
    gap would choose other runs), although it has no value at the end."""
    ds = _with_front_error(_sweep({"mg": [[0.0, 0.001, 0.001]] * 3}),
                           [[np.nan, -0.12, np.nan], [np.nan, 0.04, np.nan], [np.nan, 0.008, np.nan]])
    formulations = summarise(ds)
    label = "viscous=mg, kernel=gaussian"
    by_gap = {row.target: row.run for row in time_to_accuracy(formulations)}
    by_front = {row.target: row.run for row in time_to_accuracy(formulations, accuracy="front_error")}
    assert by_gap == dict.fromkeys(TARGETS, "mg10")
    assert by_front == {0.10: "mg20", 0.05: "mg20", 0.02: "mg40", 0.01: "mg40"}
    assert formulations[0].label == label
    assert not np.isfinite(formulations[0].recorded["front_error"].end).any()


def test_the_named_accuracy_gets_a_pareto_panel_of_its_largest_value_and_an_unknown_one_is_refused():
    ds = _with_front_error(_sweep({"mg": [[0.0, 0.001, 0.001]] * 3}),
                           [[np.nan, -0.12, np.nan], [np.nan, 0.04, np.nan], [np.nan, 0.008, np.nan]])
    formulations = summarise(ds)
    titles = [title for title, _, _ in panels(formulations, "front_error")]
    assert "front_error (max over t)" in titles and "front_error (end)" not in titles  # no value at the end
    largest = dict((title, errors) for title, _, errors in panels(formulations, "front_error"))
    assert list(largest["front_error (max over t)"][0]) == [0.12, 0.04, 0.008]
    assert "front_error (max over t)" not in [title for title, _, _ in panels(formulations)]
    with pytest.raises(CaseError, match="--accuracy surge_front_error: the runs recorded no error of that name.*"
                                        "kinetic_energy_error, front_error"):
        accuracy_of(formulations, "surge_front_error")
    assert accuracy_of(formulations, None) == GAP


def test_a_run_that_stopped_early_is_not_on_the_pareto_plot():
    """A diverged run's short wall time and its error over part of the time put it on the front
    (the dam break's knobs sweep: delta-SPH off with MG, diverged at T = 3.06 in 4 s, largest
    error 94%, drew the front's first step)."""
    ds = _sweep({"mg": [[0.0, 0.2, 0.2], [0.0, 0.03, 0.03], [0.0, 0.005, 0.005]]},
                {"mg": ["diverged", "completed", "failed"]})
    (f,) = summarise(ds)
    assert list(plotted(f, f.recorded[GAP].largest)) == [False, True, False]
