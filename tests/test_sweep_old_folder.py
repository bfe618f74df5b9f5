"""A sweep folder written before the sweep path became the sphflow.sweep package still resumes.

tests/data/sweep_folder_4f7906f is what `sphflow.runner.run_sweep` of commit 4f7906f wrote for
its sweep.yaml (one run, then killed before combining: the folder as written, minus its .lock,
progress file and sweep.nc). Regression guard of the manifest format, from sphflow's own output.
"""
import json
import shutil
from pathlib import Path

import xarray as xr

from sphflow.sweep.executors import run_sweep
from sphflow.sweep.manifest import Manifest
from sphflow.sweep.spec import load_sweep

OLD = Path(__file__).resolve().parent / "data" / "sweep_folder_4f7906f"


def test_an_old_sweep_folder_keeps_its_completed_run_and_runs_the_new_one(tmp_path):
    folder = tmp_path / "old"
    shutil.copytree(OLD, folder)
    manifest_file = folder / "out" / "manifest.json"
    old = json.loads(manifest_file.read_text())
    old["sweep"] = str(folder / "sweep.yaml")  # the absolute path the old sweep ran from, now here
    manifest_file.write_text(json.dumps(old, indent=1))
    (done,) = old["runs"]
    dataset = folder / "out" / "runs" / f"{done['id']}.nc"
    before = dataset.stat()

    spec = folder / "sweep.yaml"  # the same sweep, grown by a value of its grid
    spec.write_text(spec.read_text().replace("fluid.nu: [0.05]", "fluid.nu: [0.05, 0.1]"))
    manifest = run_sweep(load_sweep(spec), folder / "out", workers=1)

    kept = manifest.runs[done["id"]]
    assert (kept.status, kept.message, kept.wall_time_s) == (done["status"], done["message"], done["wall_time_s"])
    assert (dataset.stat().st_ino, dataset.stat().st_mtime_ns) == (before.st_ino, before.st_mtime_ns)
    assert [r.status for r in Manifest.load(folder / "out").runs.values()] == ["completed", "completed"]
    with xr.open_dataset(folder / "out" / "sweep.nc") as ds:
        assert list(ds.nu.values) == [0.05, 0.1] and list(ds.status.values) == ["completed", "completed"]
