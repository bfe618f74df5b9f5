#!/usr/bin/env python3
"""Pair-loop cost of this tree's template against another checkout's, in one process.

Timing two trees in two processes on a shared machine scatters by tens of per cent; here both
templates are rendered for the same case (this tree's codegen, the other tree's
``sphflow/templates/pair_loop.py.tmpl``) and called alternately on the same particles, so load
hits both alike. Prints the minimum and median ms of one right-hand side of each and their ratios;
the two must give the same acc (checked).

    python benchmarks/loop_ab.py --old /path/to/checkout cases/poiseuille.yaml --resolution 60
"""
from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

import numpy as np

from sphflow import codegen
from sphflow.compose import compose
from sphflow.config import load_case, parse_overrides
from sphflow.simulation import Simulation


class _Template:
    """Stands in for importlib.resources' folder: the other tree's template."""

    def __init__(self, path: Path):
        self.path = path

    def joinpath(self, _name):
        return self.path


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("case", type=Path)
    ap.add_argument("--old", type=Path, required=True, help="checkout whose template to compare with")
    ap.add_argument("--resolution", type=int, required=True)
    ap.add_argument("--calls", type=int, default=300, help="calls of each loop, alternating")
    args = ap.parse_args()
    case = load_case(args.case, parse_overrides([f"discretization.resolution={args.resolution}",
                                                 "output.diagnostics=[energy]"]))
    sim = Simulation(compose(case))
    P, r = sim.particles, sim.rhs_fn
    sim.rhs(0.0, P.x, P.v, P.rho)  # fills the neighbour list and the wall state
    real = codegen.files
    codegen.files = lambda _package: _Template(args.old / "sphflow" / "templates" / "pair_loop.py.tmpl")
    try:
        old = codegen.load(r.scheme.loop_spec(P.dim))
    finally:
        codegen.files = real
    nb, nf = r.neighbours, r.n_fluid
    common = (P.x, P.v, r.vv, P.rho, P.m, r.vol, r.p, r.eprm, r.g, r.phys.h, r.vprm, r.diffusion, r.grad, r.wprm, nf,
              nb.offsets, nb.nbr, r.drho_all, r.acc_all, r.avisc_all, r.npairs)
    split = () if r.split is None else (r.split.all,)
    calls = {"old": lambda: old.rhs(*common), "new": lambda: r.loop.rhs(*common, *split)}
    acc = {}
    for name, call in calls.items():
        call()
        acc[name] = r.acc_all.copy()
    assert np.array_equal(acc["old"], acc["new"]), "the two loops give different accelerations"
    times = {name: [] for name in calls}
    for _ in range(args.calls):
        for name, call in calls.items():
            t0 = time.perf_counter()
            call()
            times[name].append(time.perf_counter() - t0)
    lo = {k: min(v) for k, v in times.items()}
    mid = {k: statistics.median(v) for k, v in times.items()}
    print(f"{args.case.stem}, resolution {args.resolution}: {nf} fluid, {P.n - nf} wall particles; "
          f"old {1e3 * lo['old']:.3f} / {1e3 * mid['old']:.3f} ms, new {1e3 * lo['new']:.3f} / {1e3 * mid['new']:.3f} ms "
          f"(min / median); new / old {lo['new'] / lo['old']:.3f} / {mid['new'] / mid['old']:.3f}")


if __name__ == "__main__":
    main()
