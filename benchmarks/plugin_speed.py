#!/usr/bin/env python3
"""Speed of a viscous operator from a third-party distribution against the built-ins, on the same particles.

The pair loop is generated per plugin combination and imports the operator by its target, so a
plugin outside the repository is compiled into the same loop as a built-in. This times one
right-hand side (continuity + pressure gradient + viscous term; the neighbour list built once
beforehand) for:

* ``monaghan_gingold`` and ``morris``: built-ins (``sphflow_std``);
* ``takeda``: the example distribution ``plugins/sphflow-takeda`` (it also needs d^2W/dr^2, one
  square root and one more kernel evaluation per pair: a cost of its formula, not of the plugin route);
* ``mg (external copy)``: MG's own source copied into a module outside every distribution,
  passed to RightHandSide by its "module:attribute" target: the same formula by the plugin route, so its ratio to
  the built-in MG isolates the cost of being a plugin.

Particles: the 2D jittered lattice of benchmarks/rhs_throughput.py (renormalised Gaussian, h/dx =
4/3, ~44 neighbours), sorted by cell. Operators are timed in turns (round-robin) so a busy machine
slows them alike; the table gives the median and the minimum over the repeats.

    python benchmarks/plugin_speed.py [--n 40000] [--threads 1] [--repeats 30]
"""
import argparse
import importlib
import inspect
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from rhs_throughput import jittered_lattice  # noqa: E402


def external_copy_of_mg(folder: Path) -> str:
    """Write MG's module source as ``sphflow_bench_external_mg`` in ``folder``; return its target."""
    from sphflow_std.viscous import monaghan_gingold

    (folder / "sphflow_bench_external_mg.py").write_text(inspect.getsource(monaghan_gingold))
    sys.path.insert(0, str(folder))
    importlib.invalidate_caches()
    return "sphflow_bench_external_mg:OPERATOR"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=40_000)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--repeats", type=int, default=30)
    a = ap.parse_args()

    import numba

    from sphflow.model import registry
    from sphflow.loop.rhs import Physics, RightHandSide

    numba.set_num_threads(a.threads)
    x, dx = jittered_lattice(a.n)
    n = len(x)
    v = np.column_stack([x[:, 0] - 0.5, -(x[:, 1] - 0.5)])
    rho, m = np.ones(n), np.full(n, dx * dx)
    phys = Physics(dim=2, h=4 / 3 * dx, rho0=1.0, c0=10.0, mu=1e-3)

    with tempfile.TemporaryDirectory() as tmp:
        targets = {"monaghan_gingold": "monaghan_gingold", "morris": "morris"}
        if "takeda" in registry.names("viscous"):
            targets["takeda"] = "takeda"
        else:
            print("takeda is not installed (pip install -e plugins/sphflow-takeda): timing the others")
        external = external_copy_of_mg(Path(tmp))
        rhs = {}
        targets["mg (external copy)"] = external
        for label, name in targets.items():
            r = RightHandSide(n, phys, "gaussian", name)
            r(0.0, x, v, rho, m)  # compile or load from the cache
            rhs[label] = r
        order = rhs["monaghan_gingold"].neighbours.cells.order
        x, v = x[order].copy(), v[order].copy()
        for r in rhs.values():  # build every list on the sorted particles, outside the timing
            r.neighbours.invalidate()
            r(0.0, x, v, rho, m)
        times = {label: [] for label in rhs}
        for _ in range(a.repeats):
            for label, r in rhs.items():
                t0 = time.perf_counter()
                r(0.0, x, v, rho, m)
                times[label].append(time.perf_counter() - t0)
        pairs = int(rhs["monaghan_gingold"].npairs.sum())

    base_med = float(np.median(times["monaghan_gingold"]))
    base_min = float(np.min(times["monaghan_gingold"]))
    print(f"N = {n} particles (2D, Gaussian, h/dx = 4/3), {pairs} pairs, {a.threads} thread(s), "
          f"{a.repeats} repeats in turns")
    print(f"{'operator':<20} {'distribution':<16} {'median ms':>9} {'min ms':>7} {'/ MG median':>11} {'/ MG min':>8}")
    for label, ts in times.items():
        dist = "(temporary)" if label.startswith("mg (") else registry.info("viscous", targets[label]).distribution
        med, low = float(np.median(ts)), float(np.min(ts))
        print(f"{label:<20} {dist:<16} {1e3 * med:>9.2f} {1e3 * low:>7.2f} {med / base_med:>11.2f} {low / base_min:>8.2f}")
    if "takeda" in times:
        print(f"takeda / monaghan_gingold (median): {np.median(times['takeda']) / base_med:.2f}; "
              f"takeda / morris: {np.median(times['takeda']) / np.median(times['morris']):.2f}")
    print(f"external MG copy / built-in MG (median): {np.median(times['mg (external copy)']) / base_med:.2f}")


if __name__ == "__main__":
    main()
