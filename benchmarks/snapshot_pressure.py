#!/usr/bin/env python3
"""A snapshot's fluid pressure: the loop's ``fluid_state`` against ``np.vectorize`` over the equation
of state's scalar numba function (what ``Simulation.pressure`` called before issue 21's review),
on the stretching square at L/dx = 320 (102,400 particles) with a perturbed density; the fastest of
5 calls of each, checked bit-identical.

    python benchmarks/snapshot_pressure.py
"""
from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from sphflow.case.load import load_case
from sphflow.case.overrides import parse_overrides
from sphflow.model.compose import compose
from sphflow.run.simulation import Simulation

CASE = Path(__file__).resolve().parents[1] / "cases" / "stretch.yaml"


def fastest(call, times: int = 5) -> float:
    best = float("inf")
    for _ in range(times):
        t0 = time.perf_counter()
        call()
        best = min(best, time.perf_counter() - t0)
    return best


def main() -> None:
    sim = Simulation(compose(load_case(CASE, parse_overrides(["discretization.resolution=320"]))))
    P, r = sim.particles, sim.rhs_fn
    nf = r.n_fluid
    rho = P.rho * np.random.default_rng(1).uniform(0.99, 1.01, P.n)
    vectorized = np.vectorize(sim.model.eos.plugin.pressure, otypes=[float], excluded={1})
    state = lambda: r.loop.fluid_state(rho, P.m, r.p, r.vol, r.eprm, nf)  # noqa: E731
    state()  # loaded from numba's cache (or compiled)
    t_vec = fastest(lambda: vectorized(rho[:nf], r.eprm))
    t_state = fastest(state)
    assert np.array_equal(vectorized(rho[:nf], r.eprm), r.p[:nf]), "the two pressures differ"
    print(f"{nf} fluid particles: np.vectorize {1e3 * t_vec:.1f} ms, fluid_state {1e3 * t_state:.2f} ms "
          f"(fastest of 5), bit-identical")


if __name__ == "__main__":
    main()
