"""The job runner: the pool and Dask agree, a killed sweep resumes, bad sweeps are refused
before anything runs, and every run's outcome reaches the manifest."""
import io
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import typer
import xarray as xr
from rich.console import Console
from typer.testing import CliRunner

from sphflow.io.checkpoint import checkpoint_path
from sphflow.cli.runner import status, status_table, sweep
from sphflow.sweep.summary import pareto_front, richardson
from sphflow.sweep.executors import run_sweep
from sphflow.sweep.manifest import Manifest
from sphflow.sweep.spec import load_sweep

ROOT = Path(__file__).resolve().parents[1]
TINY = ROOT / "cases/sweeps/stretch_tiny.yaml"
BASE = ROOT / "cases/stretch.yaml"

app = typer.Typer()
app.command()(sweep)
app.command()(status)


def sweep_file(tmp_path, body: str) -> Path:
    path = tmp_path / "sweep.yaml"
    path.write_text(f"base: {BASE}\n{body}")
    return path


def statuses(manifest_path: Path) -> list[str]:
    try:
        return [r["status"] for r in json.loads(manifest_path.read_text())["runs"]]
    except FileNotFoundError:
        return []


def test_local_pool_and_dask_give_the_same_combined_dataset(tmp_path):
    tiny = load_sweep(TINY)
    run_sweep(tiny, tmp_path / "pool", workers=2)
    run_sweep(tiny, tmp_path / "dask", dask_local=2)
    with xr.open_dataset(tmp_path / "pool/sweep.nc") as pool, xr.open_dataset(tmp_path / "dask/sweep.nc") as dask:
        assert dict(pool.sizes) == {"viscous": 2, "resolution": 2, "time": 5, "axis_s": 11}
        assert pool.axis_div_V_y.dims == ("viscous", "resolution", "time", "axis_s")
        assert pool.every.dims == ("resolution",) and pool.resolution.attrs["sweep_key"] == "discretization.resolution"
        assert (pool.status == "completed").all() and (pool.n_particles.sel(resolution=8) == 64).all()
        # resolution 6 records every 0.01 s: NaN at the union's 0.005 s, values at 0.01 s
        assert np.isnan(pool.kinetic_energy.sel(resolution=6, time=0.005)).all()
        assert np.isfinite(pool.kinetic_energy.sel(time=0.01)).all()
        for ds in (pool, dask):  # the wall times differ, and with them what sweep.nc was combined from
            del ds.attrs["runs_fingerprint"]
        xr.testing.assert_identical(pool.drop_vars("wall_time_s"), dask.drop_vars("wall_time_s"))


def test_a_killed_sweep_resumes_without_redoing_completed_runs(tmp_path):
    out = tmp_path / "sweep"
    script = ("import sys; from sphflow.sweep.spec import load_sweep; from sphflow.sweep.executors import run_sweep; "
              "run_sweep(load_sweep(sys.argv[1]), sys.argv[2], workers=1)")
    proc = subprocess.Popen([sys.executable, "-c", script, str(TINY), str(out)],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 120
    while time.time() < deadline and proc.poll() is None:
        now = statuses(out / "manifest.json")
        if "completed" in now and "running" in now:
            break
        time.sleep(0.05)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    done = [r.id for r in Manifest.load(out).runs.values() if r.status == "completed"]
    assert 1 <= len(done) < 4
    before = {rid: (out / "runs" / f"{rid}.nc").stat() for rid in done}

    manifest = run_sweep(load_sweep(TINY), out, workers=1)
    assert [r.status for r in manifest.runs.values()] == ["completed"] * 4
    for rid, stat in before.items():
        now = (out / "runs" / f"{rid}.nc").stat()
        assert (now.st_ino, now.st_mtime_ns) == (stat.st_ino, stat.st_mtime_ns), rid
    assert not [p for p in out.rglob("*") if p.suffix in (".part", ".tmp")]
    assert statuses(out / "manifest.json") == ["completed"] * 4


@pytest.mark.parametrize("body,words", [
    ("grid:\n  fluid.nuu: [0.1, 0.2]\n", ["fluid.nuu = 0.1", "unknown key", "did you mean 'nu'"]),
    ("grid:\n  physics.viscous: []\n", ["physics.viscous", "empty"]),
    ("grid:\n  fluid.nu: [0.05, -1]\n", ["fluid.nu = -1", "greater than or equal to 0"]),
    ("zip:\n  - discretization.resolution: [6, 8]\n    output.every: [0.01]\n",
     ["zip group 1", "unequal", "output.every"]),
    ("grdi:\n  fluid.nu: [0.1]\n", ["grdi", "did you mean 'grid'"]),
    ("grid:\n  fluid.nu: [0.05, 5.0e-2]\n", ["fluid.nu = 0.05", "resolve to the same case"]),
])
def test_bad_sweep_files_are_refused_before_any_run(tmp_path, body, words):
    path, out = sweep_file(tmp_path, body), tmp_path / "out"
    res = CliRunner().invoke(app, ["sweep", str(path), "--out", str(out)])
    assert res.exit_code == 2, res.output
    message = " ".join(res.output.split())
    assert message.count("error:") == 1 and "Traceback" not in message and str(path) in message
    for word in words:
        assert word in message, message
    assert not out.exists()


def test_run_ids_are_the_resolved_case(tmp_path):
    """Keys in another order, or a base value or plugin default written out, give the same ids."""
    a = load_sweep(sweep_file(tmp_path, "grid:\n  physics.viscous: [monaghan_gingold, morris]\n  fluid.nu: [0.05, 0.1]\n"))
    b = load_sweep(sweep_file(tmp_path, "set: {time.cfl: 0.5}\ngrid:\n  fluid.nu: [0.05, 0.1]\n"
                                        "  physics.viscous: [monaghan_gingold, {name: morris, eps: 0.01}]\n"))
    assert len(a.runs) == 4 and {r.id for r in a.runs} == {r.id for r in b.runs}
    assert all(r.case.name == r.id for r in a.runs)


def test_manifest_and_status_table_record_each_outcome(tmp_path):
    """c0 = 0.5 with cfl = 2 diverges in its first step. No timeout: a timeout here would make
    the completed run's status depend on how fast the machine starts it (the next test times a
    run out that cannot finish)."""
    path = sweep_file(tmp_path, "set: {discretization.resolution: 6, time.t_end: 0.02, output.every: 0.01, "
                                "health.max_extent_growth: 20.0}\nzip:\n"
                                "  - fluid.c0: [10.0, 0.5]\n    time.cfl: [0.5, 2.0]\n")
    out = tmp_path / "out"
    manifest = run_sweep(load_sweep(path), out, workers=2)
    found = {r.values["fluid.c0"]: r for r in Manifest.load(out).runs.values()}
    assert found[10.0].status == "completed"
    assert found[0.5].status == "diverged" and "density" in found[0.5].message
    assert [r.status for r in manifest.runs.values()] == ["completed", "diverged"]
    console = Console(file=io.StringIO(), width=300)
    console.print(status_table(out))
    table = console.file.getvalue()
    for word in ("2 runs: 1 completed, 1 diverged", "density band", "logs/"):
        assert word in table, table
    with xr.open_dataset(out / "sweep.nc") as ds:
        assert list(ds.status.values) == ["completed", "diverged"]
        assert list(ds.cfl.values) == [0.5, 2.0] and ds.c0.dims == ("c0",)


def test_a_run_over_the_timeout_is_stopped_and_recorded_failed(tmp_path):
    """t_end = 1e4 s (the patch free to spread) is hours of steps: it cannot end within the
    timeout however fast or slow the machine is, so it always runs into it."""
    path = sweep_file(tmp_path, "set: {discretization.resolution: 6, time.t_end: 10000.0, output.every: 100.0, "
                                "health.max_extent_growth: 1.0e9}\ngrid:\n  fluid.c0: [10.0]\n")
    out = tmp_path / "out"
    run_sweep(load_sweep(path), out, workers=1, timeout=5)
    (record,) = Manifest.load(out).runs.values()
    assert record.status == "failed" and "timed out" in record.message
    console = Console(file=io.StringIO(), width=300)
    console.print(status_table(out))
    table = console.file.getvalue()
    for word in ("1 runs: 1 failed", "timed out"):
        assert word in table, table


def test_richardson_and_pareto_front():
    r = np.array([20.0, 40.0, 80.0])
    e_inf, p, observed = richardson(r, 1.0 + 3.0 * r**-1.5)
    assert observed and p == pytest.approx(1.5) and e_inf == pytest.approx(1.0)
    assert richardson(r[1:], 1.0 + 3.0 * r[1:] ** -2.0) == pytest.approx((1.0, 2.0, False))
    assert list(pareto_front(np.array([3.0, 1.0, 2.0, 4.0]), np.array([0.1, 0.5, 0.6, 0.05]))) == [1, 0, 3]


def _children_running(case_dir: Path) -> list[int]:
    """PIDs of `sphflow run` children working on a case file in ``case_dir``."""
    pids = []
    for proc in Path("/proc").iterdir():
        if proc.name.isdigit():
            try:
                cmd = (proc / "cmdline").read_bytes().split(b"\0")
            except OSError:
                continue
            if b"run" in cmd and any(str(case_dir).encode() in part for part in cmd):
                pids.append(int(proc.name))
    return pids


def test_a_worker_that_dies_fails_only_its_run_which_resume_continues(tmp_path):
    """SIGKILL one run's process mid-run: that run is failed, the others complete; the sweep
    run again resumes the failed one from its checkpoint and completes it."""
    body = ("set: {time.t_end: 1.0, output.every: 0.01}\n"
            "grid:\n  physics.viscous: [monaghan_gingold, morris]\n  discretization.resolution: [8]\n")
    out = tmp_path / "sweep"
    proc = subprocess.Popen([sys.executable, "-c",
                             "import sys; from sphflow.sweep.spec import load_sweep; "
                             "from sphflow.sweep.executors import run_sweep; run_sweep(load_sweep(sys.argv[1]), sys.argv[2], workers=1)",
                             str(sweep_file(tmp_path, body)), str(out)],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline, victim = time.time() + 300, None
    while time.time() < deadline and victim is None:
        parts = list((out / "runs").glob("*.nc.part")) if (out / "runs").exists() else []
        pids = _children_running(out)
        # killed once it has a checkpoint to resume from, whatever the load (a fixed size of the
        # .part came before the first checkpoint on a loaded machine, and the rerun started afresh)
        if pids and any(checkpoint_path(p.with_name(p.name[:-len(".part")])).exists() for p in parts):
            victim = pids[0]
        time.sleep(0.05)
    assert victim is not None
    os.kill(victim, signal.SIGKILL)
    proc.wait(timeout=300)
    first = sorted(r.status for r in Manifest.load(out).runs.values())
    assert first == ["completed", "failed"], first
    failed = next(r for r in Manifest.load(out).runs.values() if r.status == "failed")
    manifest = run_sweep(load_sweep(sweep_file(tmp_path, body)), out, workers=1)
    assert [r.status for r in manifest.runs.values()] == ["completed", "completed"]
    assert "--resume" in (out / "logs" / f"{failed.id}.log").read_text()
    assert not [p for p in out.rglob("*") if p.suffix in (".part", ".tmp")]
