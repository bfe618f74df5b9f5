#!/usr/bin/env python3
"""Cold and warm start of `sphflow run` on a small case (1,600 particles, one time step).

Cold: empty numba caches (NUMBA_CACHE_DIR and SPHFLOW_CACHE_DIR point to a new folder), so every
jitted function compiles. Warm: the same command again, loading everything from the caches.
The figure is the whole command's wall time, i.e. start-up plus one RK4 step and two frames.

    python benchmarks/startup.py [--repeats 3]
"""
import argparse
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
SPHFLOW = Path(sys.executable).with_name("sphflow")
ARGS = ["run", str(REPO / "cases" / "stretch.yaml"), "--set", "discretization.resolution=40",
        "--set", "time.t_end=0.0004", "--set", "output.every=0.0004"]


def timed(env, out):
    t0 = time.perf_counter()
    subprocess.run([str(SPHFLOW), *ARGS, "--out", out], env=env, check=True, capture_output=True)
    return time.perf_counter() - t0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3)
    a = ap.parse_args()
    cold, warm = [], []
    for _ in range(a.repeats):
        cache = tempfile.mkdtemp(prefix="sphflow-bench-")
        env = {**os.environ, "NUMBA_CACHE_DIR": f"{cache}/numba", "SPHFLOW_CACHE_DIR": f"{cache}/sphflow"}
        cold.append(timed(env, f"{cache}/out"))
        warm.append(timed(env, f"{cache}/out"))
        shutil.rmtree(cache)
    print(f"cold start (empty caches)  median {statistics.median(cold):6.2f} s  runs {', '.join(f'{c:.2f}' for c in cold)}")
    print(f"warm start (caches hit)    median {statistics.median(warm):6.2f} s  runs {', '.join(f'{w:.2f}' for w in warm)}")


if __name__ == "__main__":
    main()
