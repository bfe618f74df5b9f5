#!/usr/bin/env python3
"""Cost per fluid particle of the wall and periodic cases against the free patch (issue 14).

Each case runs at the resolution that gives it about the same number of FLUID particles as the
stretching square (cases/stretch.yaml, the free patch), with the same kernel, h/dx, integrator
and viscous operator, for about ``--steps`` steps (time.t_end from the case's own time step,
output.every so every run writes ``--frames`` frames; snapshots off; health checks and
diagnostics as the case file sets them). Each measurement is one real ``sphflow run`` through
benchmarks/run_throughput.py's driver, in a process of its own after an untimed warm-up run.
The cases alternate round-robin ``--repeats`` times; the table gives the medians, and each
ratio to the free patch is the median of the ratios within one round (the same minutes).

    python benchmarks/case_throughput.py                      # ~6,400 and ~25,600 fluid particles, 2 and 1 threads
    python benchmarks/case_throughput.py --fluid 1600 --threads 1 --steps 50 --repeats 1   # a quick look
    python benchmarks/case_throughput.py --variant hydrostatic_tank:physics.density_diffusion=null
    python benchmarks/case_throughput.py --tree /path/to/other/checkout   # each row also by that tree's sphflow

A ``--variant CASE:KEY=VALUE[,KEY=VALUE...]`` adds a row of that case with those overrides
(values read as YAML), to tell apart what a case's extra cost comes from. ``--tree`` runs every
row also with another source tree's sphflow (and its case files), alternating with this one, each
tree's ratios against its own free patch.

Columns: fluid and wall particles, all over fluid (the share of the particle count that walls
add), pairs per fluid particle (in the last right-hand side), right-hand sides per neighbour-list
build, microseconds per step and per right-hand side per fluid particle, and the ratios to the
free patch of the cost per step, per right-hand side and per pair.
"""
from __future__ import annotations

import argparse
import math
import statistics
import sys
import yaml
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
from run_throughput import ROOT, measure_case  # noqa: E402

from sphflow.model.compose import compose  # noqa: E402
from sphflow.case.load import load_case  # noqa: E402
from sphflow.errors import CaseError  # noqa: E402

FREE = "stretch"
# case file stem -> what its boundaries are
CASES = {
    FREE: "free surface all round",
    "taylor_green": "periodic box",
    "poiseuille": "walls, periodic x, body force",
    "couette": "walls (one moving), periodic x",
    "hydrostatic_tank": "walls, gravity, free surface",
    "standing_wave": "wall, periodic x, gravity, free surface",
}
# the same numerics in every case (all the case files set these today; the overrides keep it so)
SAME = {"discretization.kernel": "gaussian", "discretization.h_over_dx": 4 / 3, "time.integrator": "rk4",
        "physics.viscous": "monaghan_gingold", "output.snapshots": False}


def particles(case_file: Path, resolution: int, extra: dict) -> tuple[int, int, float] | None:
    """(fluid, wall particles, first time step) of a case at a resolution; None where the scene
    refuses the resolution (e.g. a depth that is no whole number of spacings)."""
    try:
        model = compose(load_case(case_file, {**SAME, **extra, "discretization.resolution": resolution}))
        init = model.scene.build(model.case.scene.opts, model.scene_context)
    except CaseError:
        return None
    fluid = len(init.m)
    walls = sum(len(w.m) for w in init.walls.values())
    vmax = math.sqrt(float((init.v**2).sum(axis=1).max()))
    return fluid, walls, min(model.dt_limits(vmax, 0.0).values())


def matching_resolution(case_file: Path, fluid_target: int, extra: dict) -> tuple[int, int, int, float]:
    """(resolution, fluid, walls, dt) of the resolution whose fluid count is nearest the target:
    fluid ~ resolution^dim, so scale from a coarse one and look at the neighbours."""
    probe = 20
    fluid, _, _ = particles(case_file, probe, extra) or particles(case_file, probe + 1, extra)
    dim = compose(load_case(case_file, {**SAME, **extra})).dim
    guess = round(probe * (fluid_target / fluid) ** (1 / dim))
    found = [(r, *p) for r in range(max(2, guess - 3), guess + 4) if (p := particles(case_file, r, extra))]
    return min(found, key=lambda r: abs(r[1] - fluid_target))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--fluid", type=int, nargs="+", default=[6400, 25600], help="fluid particles to match")
    ap.add_argument("--threads", type=int, nargs="+", default=[2, 1], help="NUMBA_NUM_THREADS of the runs")
    ap.add_argument("--steps", type=int, default=200, help="about this many steps per timed run")
    ap.add_argument("--frames", type=int, default=10, help="output frames per timed run")
    ap.add_argument("--repeats", type=int, default=3, help="round-robin rounds; medians are shown")
    ap.add_argument("--cases", nargs="+", default=list(CASES), choices=list(CASES),
                    help="case files (stems in cases/); the free patch is always run")
    ap.add_argument("--variant", type=variant, action="append", default=[],
                    help="CASE:KEY=VALUE[,KEY=VALUE...]: also that case with those overrides (repeatable)")
    ap.add_argument("--tree", type=Path, action="append", default=[],
                    help="another source tree to run beside this one (repeatable)")
    args = ap.parse_args()
    trees = [ROOT, *[t.resolve() for t in args.tree]]
    rows = {name: (name, {}) for name in [FREE] + [c for c in args.cases if c != FREE]}
    rows.update(args.variant)

    print(f"about {args.steps} steps and {args.frames} frames per run, median of {args.repeats} round-robin "
          f"rounds; {', '.join(f'{k} = {v:.4g}' if isinstance(v, float) else f'{k} = {v}' for k, v in SAME.items())}\n")
    print("| case | boundaries | resolution | fluid | wall | all / fluid | pairs per fluid | threads | steps | rhs | "
          "rhs per list build | µs per step per fluid | µs per rhs per fluid | ratio per step | ratio per rhs | "
          "ratio per pair |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for target in args.fluid:
        setups = {}
        for label, (name, extra) in rows.items():
            case_file = ROOT / "cases" / f"{name}.yaml"
            resolution, fluid, walls, dt = matching_resolution(case_file, target, extra)
            every = args.steps * dt / args.frames
            # t_end exactly the run's last frame time (frames * every): one ulp past it, a run takes a
            # sliver step of ~1e-18 s at the end, which its health check calls a collapsed time step
            setups[label] = (case_file, resolution, fluid, walls,
                             {**SAME, **extra, "discretization.resolution": resolution,
                              "time.t_end": args.frames * every, "output.every": every})
        for threads in args.threads:
            rounds = [{(tree, label): measure_case(tree, tree / "cases" / file.name, overrides, threads)
                       for tree in trees for label, (file, _, _, _, overrides) in setups.items()}
                      for _ in range(args.repeats)]
            for tree in trees:
                for label, (_, resolution, fluid, walls, _) in setups.items():
                    name = label if len(trees) == 1 else f"{label} [{tree}]"
                    _row(name, CASES[rows[label][0]], resolution, fluid, walls, threads,
                         [{k[1]: r for k, r in rd.items() if k[0] == tree} for rd in rounds], label)


def variant(text: str) -> tuple[str, tuple[str, dict]]:
    """``CASE:KEY=VALUE,...`` -> (row label, (case, overrides))."""
    name, _, assignments = text.partition(":")
    if name not in CASES or "=" not in assignments:
        raise argparse.ArgumentTypeError(f"{text!r}: write CASE:KEY=VALUE[,KEY=VALUE...], CASE one of {', '.join(CASES)}")
    extra = {k: yaml.safe_load(v) for k, v in (a.split("=", 1) for a in assignments.split(","))}
    return f"{name} ({assignments})", (name, extra)


def _row(name: str, boundaries: str, resolution: int, fluid: int, walls: int, threads: int, rounds: list[dict],
         label: str) -> None:
    """One table row: ``rounds`` maps row labels to runs of one tree, one dict per round."""
    runs = [r[label] for r in rounds]
    r = runs[0]
    if (r["n_fluid"], r["n"] - r["n_fluid"]) != (fluid, walls):
        sys.exit(f"{name}: the run has {r['n_fluid']} fluid and {r['n'] - r['n_fluid']} wall particles, "
                 f"the scene built {fluid} and {walls}")

    def per_step(s):
        return s["wall"] / s["steps"] / s["n_fluid"]

    def per_rhs(s):
        return s["wall"] / s["rhs"] / s["n_fluid"]

    def per_pair(s):
        return s["wall"] / s["rhs"] / s["pairs"]

    def ratio(cost):
        return statistics.median(cost(rd[label]) / cost(rd[FREE]) for rd in rounds)

    builds = f"{r['rhs'] / r['builds']:.1f}" if r["builds"] else "n/a"
    print(f"| {name} | {boundaries} | {resolution} | {fluid} | {walls} | {r['n'] / fluid:.2f} | "
          f"{r['pairs'] / fluid:.1f} | {threads} | {r['steps']} | {r['rhs']} | {builds} | "
          f"{1e6 * statistics.median(map(per_step, runs)):.3g} | {1e6 * statistics.median(map(per_rhs, runs)):.3g} | "
          f"{ratio(per_step):.2f} | {ratio(per_rhs):.2f} | {ratio(per_pair):.2f} |", flush=True)


if __name__ == "__main__":
    main()
