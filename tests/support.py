"""Shared helpers of the test suite: lattices, fields and an independent CLI runner."""
import json
import subprocess
import sys
import time
from pathlib import Path

import numpy as np


def lattice(n_side: int, dx: float, dim: int) -> np.ndarray:
    """A cubic lattice of n_side**dim points centred on the origin (a point sits at 0 if odd)."""
    g = (np.arange(n_side) - (n_side - 1) / 2) * dx
    return np.stack(np.meshgrid(*([g] * dim), indexing="ij"), -1).reshape(-1, dim)


SPHFLOW = Path(sys.executable).with_name("sphflow")  # the installed console script


def sphflow(*args, cwd=None, timeout=600):
    """Run the installed CLI as a user does, in a fresh process; returns the CompletedProcess."""
    return subprocess.run([str(SPHFLOW), *map(str, args)], capture_output=True, text=True, cwd=cwd, timeout=timeout)


def run_dataset(out: Path, case: str, *sets: str, timeout=600):
    """``sphflow run case --set S ... --out out`` as a user types it; its dataset, opened with
    xarray. A run that does not complete fails the caller (a fixture: an error, not a test's
    expected failure)."""
    import xarray as xr

    done = sphflow("run", case, *[a for s in sets for a in ("--set", s)], "--out", out, timeout=timeout)
    assert done.returncode == 0, done.stderr
    return xr.open_dataset(done.stdout.strip().splitlines()[-1])


def progress_file(dataset: Path) -> Path:
    """OUT/<name>.progress.json, the file a run keeps beside OUT/<name>.nc(.part)."""
    return dataset.with_name(dataset.name.removesuffix(".part").removesuffix(".nc") + ".progress.json")


def run_progress(dataset: Path) -> dict | None:
    """The run's progress record (status, t, t_end, step, frames), None before its first frame. The
    run replaces the file atomically, so it is read whole; the netCDF file being written is never
    opened (HDF5 can fail reading it mid-write: "NetCDF: HDF error")."""
    path = progress_file(dataset)
    return json.loads(path.read_text()) if path.exists() else None


def frames_written(dataset: Path) -> int:
    """Frames the run writing ``dataset`` (its .nc or .nc.part path) has synced so far."""
    record = run_progress(dataset)
    return 0 if record is None else record["frames"]


def signal_after_frames(args, part: Path, frames: int, sig) -> int:
    """Start the CLI command ``args`` (a list), send it ``sig`` once the run writing ``part`` (its
    dataset) has written ``frames`` frames; returns its exit code."""
    proc = subprocess.Popen(list(map(str, args)), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 300
    while frames_written(part) < frames and time.time() < deadline and proc.poll() is None:
        time.sleep(0.05)
    proc.send_signal(sig)
    proc.communicate(timeout=120)
    return proc.returncode


def small_sweep(folder: Path, base: str, body: str):
    """Run the sweep ``base:`` (a case file of the repository) plus ``body`` in ``folder``; every
    run must complete. Returns (output folder, manifest)."""
    from sphflow.sweep.executors import run_sweep
    from sphflow.sweep.spec import load_sweep

    spec = folder / "sweep.yaml"
    spec.write_text(f"base: {Path(__file__).resolve().parents[1] / base}\n{body}")
    manifest = run_sweep(load_sweep(spec), folder / "out", workers=1)
    assert all(r.status == "completed" for r in manifest.runs.values()), [r.status for r in manifest.runs.values()]
    return folder / "out", manifest

