#!/usr/bin/env python3
"""What the minimum image of a periodic axis costs in the pair loop, per pair.

The stretching square's particles (cases/stretch.yaml at L/dx = ``--resolution``) go through two
right-hand sides: the loop sphflow generates for the case (no periodic axis), and the loop it
generates for the same scheme with both axes periodic, of period 4 L, which no pair crosses:
the same particles, pairs and sums (checked), so the difference is the wrap arithmetic
alone (done for every candidate of the Verlet list). One right-hand side after the other,
alternating, ``--repeats`` times in this process; the fastest of each is shown (the loop's own
cost: on a busy machine a median also measures the scheduler).

    python benchmarks/periodic_image_cost.py [--resolution 80 160] [--threads 1] [--repeats 15]
"""
from __future__ import annotations

import argparse
import dataclasses
import os
import time
from pathlib import Path

CASE = Path(__file__).resolve().parents[1] / "cases" / "stretch.yaml"


def seconds_per_rhs(rhs, particles) -> float:
    t0 = time.perf_counter()
    rhs(0.0, particles.x, particles.v, particles.rho, particles.m)
    return time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--resolution", type=int, nargs="+", default=[80, 160], help="L/dx of the square")
    ap.add_argument("--threads", type=int, default=1, help="numba threads")
    ap.add_argument("--repeats", type=int, default=15, help="alternating right-hand sides of each loop")
    args = ap.parse_args()
    os.environ["NUMBA_NUM_THREADS"] = str(args.threads)  # before numba starts its threads
    import numba

    from sphflow.model.compose import compose
    from sphflow.case.load import load_case
    from sphflow.loop.rhs import RightHandSide
    from sphflow.run.simulation import Simulation

    numba.set_num_threads(args.threads)
    print(f"{args.threads} thread(s), fastest of {args.repeats}\n")
    print("| L/dx | particles | pairs per particle | candidates per particle | plain loop [ms] | "
          "periodic loop [ms] | periodic / plain |")
    print("|---|---|---|---|---|---|---|")
    for resolution in args.resolution:
        sim = Simulation(compose(load_case(CASE, {"discretization.resolution": resolution})))
        plain, P = sim.rhs_fn, sim.particles
        far = 4.0 * sim.model.case.scene.opts.L
        periodic = RightHandSide(P.n, plain.phys, dataclasses.replace(sim.model.scheme(), period=(far,) * P.dim))
        loops = {"plain": plain, "periodic": periodic}
        times = {name: [] for name in loops}
        for rhs in loops.values():
            seconds_per_rhs(rhs, P)  # compile or load, build the list
        if not (plain.npairs == periodic.npairs).all():
            raise SystemExit("the periodic loop found other pairs than the plain one: the period is too short")
        for _ in range(args.repeats):
            for name, rhs in loops.items():
                times[name].append(seconds_per_rhs(rhs, P))
        t = {name: min(ts) for name, ts in times.items()}
        print(f"| {resolution} | {P.n} | {plain.npairs.sum() / P.n:.1f} | {plain.neighbours.offsets[-1] / P.n:.1f} | "
              f"{1e3 * t['plain']:.2f} | {1e3 * t['periodic']:.2f} | {t['periodic'] / t['plain']:.2f} |")


if __name__ == "__main__":
    main()
