"""Stability at the extremes, at CI size: time step, Reynolds number, resolution, sound speed,
a body force and degenerate inputs (benchmarks/extremes_table.py holds the matrix and prints the
docs/stability.md table). Every cell is stable with its mechanical energy behaving as physics
says, or stops as diverged with the check named and only finite frames kept: never NaN in the
dataset, never a hang (each run is a subprocess with a timeout), never a traceback."""
import importlib.util
import json
import sys
from pathlib import Path

import pytest
import xarray as xr

from support import sphflow

ROOT = Path(__file__).resolve().parents[1]
_spec = importlib.util.spec_from_file_location("extremes_table", ROOT / "benchmarks/extremes_table.py")
extremes = importlib.util.module_from_spec(_spec)
sys.modules["extremes_table"] = extremes  # dataclasses look their module up by name
_spec.loader.exec_module(extremes)

RESULTS = []


@pytest.fixture(scope="module", autouse=True)
def report_table(request, tmp_path_factory):
    yield
    record = tmp_path_factory.getbasetemp() / "extremes_table.md"
    record.write_text(extremes.markdown(RESULTS) + "\n")
    counts = {"cells run": len(RESULTS), "stable": sum(r.verdict == "stable" for r in RESULTS),
              "diverged (detected)": sum(r.verdict == "diverged (detected)" for r in RESULTS),
              "known issue (xfail)": sum(not r.passed and bool(r.known_issue) for r in RESULTS),
              "failed": sum(not r.passed and not r.known_issue for r in RESULTS)}
    (tmp_path_factory.getbasetemp() / "extremes_counts.json").write_text(json.dumps(counts))
    line = "extremes: " + ", ".join(f"{k} {v}" for k, v in counts.items()) + f" (table in {record})"
    capture = request.config.pluginmanager.getplugin("capturemanager")
    if capture is not None:
        with capture.global_and_fixture_disabled():
            print("\n" + line)


def explain(res) -> str:
    return (f"{res.group} / {res.label}: {res.verdict} (expected {res.expect}); exit {res.exit_code}, "
            f"{res.status}: {res.message}; E rise {res.worst_rise}, E_k rise {res.ek_rise} vs E_e {res.ee_max}\n"
            f"{res.stderr[-2000:]}")


CELLS = [pytest.param(c, id=f"{c.group}: {c.label}",
                      marks=[pytest.mark.xfail(strict=True, reason=c.known_issue)] if c.known_issue else [])
         for c in extremes.CELLS]


@pytest.mark.parametrize("cell", CELLS)
def test_cell_is_stable_or_detected(cell, tmp_path):
    res = extremes.run_cell(cell, tmp_path / "out", timeout=300)
    RESULTS.append(res)
    assert res.exit_code is not None, explain(res)  # a hang
    assert "Traceback" not in res.stderr, explain(res)
    assert res.finite, explain(res)  # never NaN written as a result
    if cell.known_issue:  # it must still end cleanly: only the energy criterion fails
        assert res.exit_code in (0, 3), explain(res)
    assert res.passed, explain(res)
    if res.status == "diverged":
        assert res.check in res.message and "Likely cause" in res.message, explain(res)
        for path in (tmp_path / "out").glob("*.nc"):
            with xr.open_dataset(path) as ds:
                assert ds.sizes["time"] >= 1 and ds.attrs["status"] == "diverged"
                assert float(ds.time[-1]) <= res.t_reached  # the frames kept come before the step that failed


@pytest.mark.parametrize("kind", extremes.DEGENERATE)
def test_degenerate_input_runs_or_is_detected(kind):
    """One particle, two coincident ones (at rest, or flying apart) and no particle at all:
    through the time loop with the scene replaced (validation refuses them as cases)."""
    res = extremes.run_degenerate(kind)
    RESULTS.append(res)
    assert res.passed and res.finite, explain(res)
    if kind == "one particle":  # nothing to interact with: it coasts, E_k exactly kept
        assert res.ek_ratio == pytest.approx(1.0, abs=1e-12)
    if kind.endswith("at rest") or kind == "empty scene":  # nothing moves
        assert res.worst_rise == 0.0


@pytest.mark.parametrize("setting,words", [
    ("discretization.resolution=1", ["1 gives 1 particle", "use at least 3"]),
    ("discretization.resolution=2", ["2 gives 4 particles", "use at least 3"]),
])
def test_too_few_particles_is_bad_input(tmp_path, setting, words):
    res = sphflow("run", extremes.SQUARE, "--set", setting, "--out", tmp_path, timeout=120)
    message = " ".join(res.stderr.split())
    assert res.returncode == 2 and "Traceback" not in message, message
    assert str(extremes.SQUARE) in message and "discretization.resolution" in message
    for w in words:
        assert w in message, message
    assert not list(tmp_path.iterdir())
