#!/usr/bin/env python3
"""Right-hand-side throughput of sphflow against the reference loop, on this machine, in this run.

The work is the reference loop's: 2D, renormalised Gaussian (support 3h, h/dx = 4/3, ~44
neighbours), continuity + symmetric pressure gradient + Monaghan-Gingold viscous term, particles
on a jittered lattice sorted by cell. For each N and thread count it prints the neighbour-list
build, one right-hand side, the cost per RK4 stage with the list build amortised over the four
stages of one step (the reference's "listed" accounting; sphflow reuses its list for several
steps, so this is an upper bound), particle-steps and pairs per second, the peak memory per
particle (each N in its own process), and the ratio to ../shared/bench/reference_loop.py.
The "bare-step" columns time 20 RK4 steps of the stretching square at the same N, the list
rebuilt only when a particle moved half the skin: integrator and right-hand sides only, no dt
control, health checks or output. Real `sphflow run` steps, and the real rebuild interval,
are measured by benchmarks/run_throughput.py.

    python benchmarks/rhs_throughput.py [--n 10000 100000 1000000] [--threads 1 2] [--repeats 5]
"""
import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

# ../shared/bench beside the checkout, or beside the folder of worktrees that holds it
REFERENCE = next((folder / "shared" / "bench" / "reference_loop.py" for folder in Path(__file__).resolve().parents[2:]
                  if (folder / "shared" / "bench" / "reference_loop.py").exists()), Path("../shared/bench/reference_loop.py"))


def jittered_lattice(n_target, seed=0):
    """The reference loop's particle set: a square lattice of side 1 jittered by 5% of dx."""
    side = int(round(np.sqrt(n_target)))
    dx = 1.0 / side
    g = (np.arange(side) + 0.5) * dx
    x, y = np.meshgrid(g, g, indexing="ij")
    rng = np.random.default_rng(seed)
    x = x.ravel() + rng.uniform(-0.05, 0.05, side * side) * dx
    y = y.ravel() + rng.uniform(-0.05, 0.05, side * side) * dx
    return np.column_stack([x, y]), dx


def measure(n_target, threads, repeats):
    """One (N, threads) point, run in this process."""
    import numba

    from sphflow.loop.rhs import Physics, evaluate

    numba.set_num_threads(threads)
    x, dx = jittered_lattice(n_target)
    n = len(x)
    v = np.column_stack([x[:, 0] - 0.5, -(x[:, 1] - 0.5)])
    rho, m = np.ones(n), np.full(n, dx * dx)
    # compile or load the cache, then sort by cell as a run does
    rhs = evaluate(x, v, rho, m, Physics(dim=2, h=4 / 3 * dx, rho0=1.0, c0=10.0, mu=1e-3), "gaussian", "monaghan_gingold")
    order = rhs.neighbours.cells.order
    x, v = x[order].copy(), v[order].copy()
    builds, evals = [], []
    for _ in range(repeats):
        rhs.neighbours.invalidate()
        t0 = time.perf_counter()
        rhs.neighbours.update(x)
        builds.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        rhs(0.0, x, v, rho, m)
        evals.append(time.perf_counter() - t0)
    build, one = float(np.median(builds)), float(np.median(evals))
    stage = one + build / 4
    pairs = int(rhs.npairs.sum())
    return {
        "n_particles": n,
        "threads": threads,
        "pairs": pairs,
        "list_build_s": build,
        "rhs_s": one,
        "stage_s": stage,
        "particle_steps_per_s": n / (4 * stage),
        "pairs_per_s": pairs / stage,
        "peak_rss_bytes": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024,
    }


def bare_steps(n_target, threads, steps=20):
    """The stretching square at about n_target particles: wall time per RK4 stage over bare
    integrator steps at a fixed dt (no dt control, health checks or output)."""
    import numba

    from sphflow.model.compose import compose
    from sphflow.case.load import load_case
    from sphflow.run.simulation import Simulation

    numba.set_num_threads(threads)
    case = load_case(Path(__file__).resolve().parents[1] / "cases" / "stretch.yaml",
                     {"discretization.resolution": int(round(np.sqrt(n_target)))})
    sim = Simulation(compose(case))
    P = sim.particles
    dt = min(sim.dt_limits().values())
    sim.integrator.step(0.0, dt, P.x, P.v, P.rho, sim.rhs)  # warm-up
    evals = sim.rhs_fn.evaluations
    t0 = time.perf_counter()
    for k in range(steps):
        sim.integrator.step(k * dt, dt, P.x, P.v, P.rho, sim.rhs)
    wall = time.perf_counter() - t0
    stages = sim.rhs_fn.evaluations - evals
    return {"stage_s": wall / stages, "pairs": int(sim.rhs_fn.npairs.sum()), "n_particles": P.n}


def reference(n, threads, repeats):
    if not REFERENCE.exists():
        return None
    # a numba cache of its own: the shared folder's may be stale (written elsewhere) and read-only
    env = {**os.environ, "NUMBA_CACHE_DIR": str(Path(tempfile.gettempdir()) / "sphflow_reference_loop_cache")}
    out = subprocess.run([sys.executable, str(REFERENCE), "--n", str(n), "--threads", str(threads),
                          "--repeats", str(repeats), "--json"], capture_output=True, text=True, env=env)
    if out.returncode != 0:
        sys.exit(f"the reference loop failed:\n{out.stderr[-2000:]}")
    return json.loads(out.stdout)


def baseline_rss():
    """Peak RSS of the same process on a tiny case: interpreter, numpy, numba, the loops."""
    return child(2500, 1, 1)["peak_rss_bytes"]


def child(n, threads, repeats):
    out = subprocess.run([sys.executable, __file__, "--child", str(n), str(threads), str(repeats)],
                         capture_output=True, text=True, check=True, env={**os.environ})
    return json.loads(out.stdout)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, nargs="+", default=[10_000, 100_000, 1_000_000])
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--child", type=int, nargs=3, help=argparse.SUPPRESS)
    a = ap.parse_args()
    if a.child:
        n, threads, repeats = a.child
        print(json.dumps({**measure(n, threads, repeats), "run": bare_steps(n, threads)}))
        return
    base = baseline_rss()
    print(f"{'N':>9} {'thr':>3} {'list ms':>8} {'rhs ms':>8} {'stage ms':>9} {'Mpart-steps/s':>13} "
          f"{'Mpairs/s':>9} {'B/particle':>10} {'ref Mpairs/s':>12} {'ratio':>6} "
          f"{'bare stage ms':>13} {'bare ratio':>10}")
    per_step = {}
    for n in a.n:
        for t in a.threads:
            r = child(n, t, a.repeats)
            ref = reference(n, t, a.repeats)
            ratio = r["pairs_per_s"] / ref["pairs_per_s"] if ref else float("nan")
            mem = (r["peak_rss_bytes"] - base) / r["n_particles"]
            run = r["run"]
            run_ratio = run["pairs"] / run["stage_s"] / ref["pairs_per_s"] if ref else float("nan")
            per_step[(n, t)] = run["stage_s"] * 4 / run["n_particles"]
            print(f"{r['n_particles']:>9} {t:>3} {1e3 * r['list_build_s']:>8.2f} {1e3 * r['rhs_s']:>8.2f} "
                  f"{1e3 * r['stage_s']:>9.2f} {r['particle_steps_per_s'] / 1e6:>13.3f} {r['pairs_per_s'] / 1e6:>9.1f} "
                  f"{mem:>10.0f} {ref['pairs_per_s'] / 1e6 if ref else float('nan'):>12.1f} {ratio:>6.2f} "
                  f"{1e3 * run['stage_s']:>13.2f} {run_ratio:>10.2f}")
    for t in a.threads:
        times = [per_step[(n, t)] for n in a.n if (n, t) in per_step]
        print(f"threads {t}: time per particle-step in bare steps, max/min over N = {max(times) / min(times):.2f}")
    if 1 in a.threads and 2 in a.threads:
        for n in a.n:
            print(f"N = {n}: 2 threads / 1 thread speed-up {per_step[(n, 1)] / per_step[(n, 2)]:.2f}")


if __name__ == "__main__":
    main()
