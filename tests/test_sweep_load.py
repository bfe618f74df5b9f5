"""Load: a sweep of 200 tiny runs on 2 workers, undisturbed and killed three times.

Slow (about 3 minutes each on 2 cores: a run is a fresh `sphflow run` process). The figures
of docs/performance.md ("Sweeps under load") are what these tests print (pytest -s)."""
import json
import os
import random
import signal
import subprocess
import time
from multiprocessing import resource_tracker
from pathlib import Path

import pytest
import xarray as xr

from sphflow.sweep.executors import run_sweep
from sphflow.sweep.spec import load_sweep
from support import SPHFLOW

ROOT = Path(__file__).resolve().parents[1]
RUNS = 200
pytestmark = pytest.mark.slow


def load_sweep_file(folder: Path) -> Path:
    """200 runs of the stretching square at L/dx = 6 to t = 0.02, differing in nu."""
    path = folder / "load.yaml"
    nus = [round(0.01 + 0.0005 * i, 6) for i in range(RUNS)]
    path.write_text(f"base: {ROOT / 'cases/stretch.yaml'}\n"
                    "set: {discretization.resolution: 6, time.t_end: 0.02, output.every: 0.01}\n"
                    f"grid:\n  fluid.nu: {json.dumps(nus)}\n")
    return path


def open_fds() -> set[str]:
    return set(os.listdir("/proc/self/fd"))


def descendants() -> list[int]:
    """PIDs of every process whose parent chain leads to this one."""
    parents = {}
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                stat = (entry / "stat").read_text()
            except OSError:
                continue
            parents[int(entry.name)] = int(stat.rsplit(")", 1)[1].split()[1])
    mine, grew = {os.getpid()}, True
    while grew:
        new = {pid for pid, ppid in parents.items() if ppid in mine} - mine
        mine |= new
        grew = bool(new)
    return sorted(mine - {os.getpid()})


def sweep_manifest(out: Path) -> list[dict]:
    return json.loads((out / "manifest.json").read_text())["runs"]


@pytest.fixture(scope="module")
def undisturbed(tmp_path_factory):
    folder = tmp_path_factory.mktemp("load")
    sweep_file = load_sweep_file(folder)
    sweep = load_sweep(sweep_file)
    # multiprocessing's resource tracker: one per interpreter, started by the first spawn pool
    # and kept until the interpreter exits; started here so the counts see only the sweep's own
    resource_tracker.ensure_running()
    fds, children = open_fds(), descendants()
    start = time.perf_counter()
    manifest = run_sweep(sweep, folder / "out", workers=2)
    wall = time.perf_counter() - start
    time.sleep(1.0)  # let the OS reap what exited just now
    return sweep_file, folder / "out", manifest, wall, (fds, open_fds()), (children, descendants())


def test_200_runs_on_2_workers_all_complete_and_leave_nothing_behind(undisturbed):
    sweep_file, out, manifest, wall, (fds_before, fds_after), (children_before, children_after) = undisturbed
    records = sweep_manifest(out)
    ids = [r["id"] for r in records]
    print(f"\n{RUNS} runs on 2 workers: {wall:.1f} s wall, {wall / RUNS:.2f} s per run; "
          f"open fds {len(fds_before)} -> {len(fds_after)}; child processes {len(children_before)} -> "
          f"{len(children_after)}")
    assert len(ids) == len(set(ids)) == RUNS
    assert {r["status"] for r in records} == {"completed"}
    assert sorted(p.name for p in (out / "runs").glob("*.nc")) == sorted(f"{i}.nc" for i in ids)
    assert not list((out / "runs").glob("*.part")) and not list((out / "runs").glob("*.ckpt.npz"))
    assert fds_after == fds_before, fds_after - fds_before
    assert children_after == children_before


def test_killed_three_times_and_restarted_ends_with_the_undisturbed_sweep_nc(tmp_path, undisturbed):
    """SIGKILL to the whole `sphflow sweep` at three random moments (seeded), a restart after each;
    the last restart runs to the end. sweep.nc then equals the undisturbed one in every value
    but the wall times."""
    sweep_file, reference, *_ = undisturbed
    out = tmp_path / "out"
    rng = random.Random(13)
    cmd = [str(SPHFLOW), "sweep", str(sweep_file), "--out", str(out), "--workers", "2"]
    kills = []
    for _ in range(3):
        proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        delay = rng.uniform(5.0, 40.0)
        time.sleep(delay)
        assert proc.poll() is None, "the sweep ended before it was killed: lower the delays"
        proc.send_signal(signal.SIGKILL)
        proc.wait()
        done = sum(r["status"] == "completed" for r in sweep_manifest(out)) if (out / "manifest.json").exists() else 0
        kills.append((round(delay, 1), done))
    final = subprocess.run(cmd, capture_output=True, text=True, timeout=1800)
    print(f"\nkilled after (s, runs completed so far): {kills}; the restart: exit {final.returncode}")
    assert final.returncode == 0, final.stderr
    records = sweep_manifest(out)
    assert len({r["id"] for r in records}) == RUNS and {r["status"] for r in records} == {"completed"}
    with xr.open_dataset(out / "sweep.nc") as a, xr.open_dataset(reference / "sweep.nc") as b:
        xr.testing.assert_identical(a.drop_vars("wall_time_s").drop_attrs(), b.drop_vars("wall_time_s").drop_attrs())
