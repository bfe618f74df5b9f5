"""Parallel efficiency of the local pool: one sweep of equal runs, on 1 worker and on 2.

The runs differ only in health.max_extent_growth, a check that never triggers here, so they
cost the same and still have distinct ids. Both legs run with NUMBA_NUM_THREADS=1, so the
ratio measures the pool and not numba's own threads; each leg's wall time is the whole sweep
(pool start, process start-up of every run, combine), as a user sees it. The target on
2 cores is a speed-up of at least 1.8. Run it on an otherwise idle machine:

    python benchmarks/sweep_parallel.py [--runs 8] [--resolution 40] [--t-end 1.0]
"""
import argparse
import os
import tempfile
import time
from pathlib import Path

import yaml

os.environ["NUMBA_NUM_THREADS"] = "1"  # before anything imports numba; inherited by every run

from sphflow.model.compose import compose  # noqa: E402
from sphflow.sweep.executors import run_sweep  # noqa: E402
from sphflow.sweep.spec import Sweep, load_sweep  # noqa: E402
from sphflow.run.simulation import warm_up  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def equal_runs(folder: Path, runs: int, resolution: int, t_end: float) -> Path:
    path = folder / "equal_runs.yaml"
    path.write_text(yaml.safe_dump({
        "base": str(ROOT / "cases/stretch.yaml"),
        "set": {"discretization.resolution": resolution, "time.t_end": t_end, "output.every": t_end / 10},
        "grid": {"health.max_extent_growth": [20.0 + i for i in range(runs)]},
    }))
    return path


def timed(sweep: Sweep, out: Path, workers: int) -> float:
    start = time.perf_counter()
    manifest = run_sweep(sweep, out, workers=workers)
    wall = time.perf_counter() - start
    statuses = {record.status for record in manifest.runs.values()}
    if statuses != {"completed"}:
        raise SystemExit(f"{out}: not every run completed ({manifest.tally()})")
    return wall


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=8)
    parser.add_argument("--resolution", type=int, default=40)
    parser.add_argument("--t-end", type=float, default=1.0)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        sweep = load_sweep(equal_runs(folder, args.runs, args.resolution, args.t_end))
        warm_up(compose(sweep.runs[0].case))  # a cold numba cache would be charged to the serial leg
        serial = timed(sweep, folder / "serial", workers=1)
        parallel = timed(sweep, folder / "parallel", workers=2)
    print(f"{args.runs} equal runs, resolution {args.resolution}, t_end {args.t_end:g} s, {os.cpu_count()} cores")
    print(f"serial (1 worker):    {serial:8.2f} s")
    print(f"parallel (2 workers): {parallel:8.2f} s")
    print(f"speed-up: {serial / parallel:.2f}x (target 1.8x), parallel efficiency {serial / parallel / 2:.0%}")


if __name__ == "__main__":
    main()
