"""Shared helpers of the test suite: lattices, fields and an independent CLI runner."""
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import xarray as xr


def lattice(n_side: int, dx: float, dim: int) -> np.ndarray:
    """A cubic lattice of n_side**dim points centred on the origin (a point sits at 0 if odd)."""
    g = (np.arange(n_side) - (n_side - 1) / 2) * dx
    return np.stack(np.meshgrid(*([g] * dim), indexing="ij"), -1).reshape(-1, dim)


SPHFLOW = Path(sys.executable).with_name("sphflow")  # the installed console script


def sphflow(*args, cwd=None, timeout=600):
    """Run the installed CLI as a user does, in a fresh process; returns the CompletedProcess."""
    return subprocess.run([str(SPHFLOW), *map(str, args)], capture_output=True, text=True, cwd=cwd, timeout=timeout)


def frames_written(part: Path) -> int:
    """Frames a run's .part dataset holds so far (0 if none yet, or caught mid-write)."""
    if not part.exists():
        return 0
    try:
        with xr.open_dataset(part, lock=False) as ds:
            return ds.sizes["time"]
    except OSError:  # caught mid-write: try again
        return 0


def signal_after_frames(args, part: Path, frames: int, sig) -> int:
    """Start the CLI command ``args`` (a list), send it ``sig`` once ``part`` holds ``frames``
    frames; returns its exit code."""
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
    from sphflow.runner import load_sweep, run_sweep

    spec = folder / "sweep.yaml"
    spec.write_text(f"base: {Path(__file__).resolve().parents[1] / base}\n{body}")
    manifest = run_sweep(load_sweep(spec), folder / "out", workers=1)
    assert all(r.status == "completed" for r in manifest.runs.values()), [r.status for r in manifest.runs.values()]
    return folder / "out", manifest

