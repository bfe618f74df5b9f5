"""Stability at the extremes: run the matrix of docs/stability.md and print its table.

Each cell is one `sphflow run` of cases/extremes/*.yaml with one or two settings changed, in
a subprocess with a timeout (a hang fails the cell), one at a time. A cell passes when it is

* stable: exit 0, every recorded value finite, and the mechanical energy behaving as physics
  says: E = E_k + E_e (+ E_g with a body force) never grows by more than ENERGY_TOL E(0) from one
  frame to the next; or
* detected: exit 3, status diverged, the message naming the health check that fired, and every
  frame kept in the dataset finite.

E_e = sum_i m_i c0^2 (ln(rho_i/rho0) + rho0/rho_i - 1) is the elastic energy of the linear
equation of state (sum_i m_i int p/rho^2 drho): the symmetric pressure gradient and the
continuity equation exchange exactly dE_k = -dE_e, so without viscosity E is conserved by the
semi-discrete scheme and the viscous operators only remove energy. E_k alone may rise, by at
most what E_e gives back. E_g = sum_i m_i beta^2 |r_i|^2 / 2 is the potential of the radial
force. Masses are rho(t=0) dx^dim (lattice scenes).

The degenerate inputs (one particle, two coincident particles, an empty scene) cannot be
written as a case: validation refuses them (too few particles to half-fill a kernel support).
They are run in-process, with the scene replaced, through sphflow.run.simulation.Simulation.

    python benchmarks/extremes_table.py                 # CI size, as tests/test_extremes.py runs it
    python benchmarks/extremes_table.py --t-end 1.0     # the docs/stability.md table
"""
from __future__ import annotations

import argparse
import math
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from sphflow.io.output import snapshots

ROOT = Path(__file__).resolve().parents[1]
SPHFLOW = Path(sys.executable).with_name("sphflow")
SQUARE = ROOT / "cases/extremes/square.yaml"
ROTATING = ROOT / "cases/extremes/rotating.yaml"
VMAX = 1.0 / math.sqrt(2.0)  # the square's largest speed, A0 L / sqrt(2), at its corners
# E may grow by at most this fraction of E(0) between frames. The semi-discrete scheme cannot
# create mechanical energy (see above); what is left is RK4's truncation error, which damps the
# resolved modes (|R(i w dt)| < 1 below w dt = 2.83), and round-off, about 1e-16 E(0) per step
# over at most ~1e4 steps here. Measured: E never rose at all between two frames of any stable
# cell. 1e-6 E(0) leaves room for round-off and flags any real source of energy.
ENERGY_TOL = 1e-6
CHECKS = ("non-finite state", "density band", "extent", "time step", "energy")


@dataclass
class Cell:
    group: str
    label: str
    case: Path = SQUARE
    sets: dict = field(default_factory=dict)
    expect: str = "either"  # "stable", "diverged" or "either" (past a bound: detected is enough)
    known_issue: str = ""  # a cell that neither stays physical nor is detected (reported, see the docs)


def c0_for(ratio: float) -> str:
    return f"{ratio * VMAX:.6g}"


# Past the acoustic bound: frames far apart, so the steps are the cfl's and not shortened to
# land on an output time, and Re = 1e5, so the viscous limit (0.125 h^2/nu) does not cap them.
SPARSE = {"output.every": 0.2, "time.t_end": 0.4, "fluid.nu": 1e-5}
CREEPING = {"fluid.nu": 10.0, "output.every": 0.01, "time.t_end": 0.05}  # Re = 0.1: the viscous limit binds

CELLS = [
    # time step: the acoustic Courant number at the bound 0.5 and past it, and the viscous number
    # at its bound 0.125 and past it (at Re = 0.1, where the viscous limit binds)
    *[Cell("time step", f"cfl = {c} (Re = 1e5)", sets={"time.cfl": c, **SPARSE},
           expect="stable" if c <= 0.5 else "either") for c in (0.5, 1.0, 2.0, 3.0, 4.0)],
    *[Cell("time step", f"Re = 0.1, viscous_number = {k}", sets={**CREEPING, "time.viscous_number": k})
      for k in (0.25, 0.5, 1.0)],
    # Reynolds number L A0 / nu (Re = 0.1 is also the viscous number at its bound, 0.125)
    Cell("Reynolds", "Re = 0.1", sets=dict(CREEPING), expect="stable"),
    Cell("Reynolds", "Re = 20", sets={"fluid.nu": 0.05}, expect="stable"),
    Cell("Reynolds", "Re = 1e5", sets={"fluid.nu": 1e-5}, expect="stable"),
    Cell("Reynolds", "inviscid (physics.viscous: null)", sets={"physics.viscous": "null"}, expect="stable"),
    Cell("Reynolds", "inviscid (fluid.nu: 0)", sets={"fluid.nu": 0}, expect="stable"),
    # resolution L/dx
    *[Cell("resolution", f"L/dx = {n}", sets={"discretization.resolution": n}, expect="stable")
      for n in (8, 12, 16, 20)],
    # sound speed, as a multiple of the largest speed: 5 to 40, and below that range
    *[Cell("sound speed", f"c0 = {k} max|u|", sets={"fluid.c0": c0_for(k)}, expect="stable") for k in (5, 10, 20, 40)],
    Cell("sound speed", "c0 = 1 max|u|", sets={"fluid.c0": c0_for(1)}),
    Cell("sound speed", "c0 = 0.5 max|u|", sets={"fluid.c0": c0_for(0.5)}, expect="diverged"),
    # the corners of the matrix
    Cell("combined", "inviscid, L/dx = 8, c0 = 5 max|u|",
         sets={"physics.viscous": "null", "discretization.resolution": 8, "fluid.c0": c0_for(5)}),
    Cell("combined", "Re = 20, cfl = 4 (the viscous limit caps the step)", sets={"time.cfl": 4.0, **SPARSE,
                                                                               "fluid.nu": 0.05}),
    Cell("combined", "inviscid, L/dx = 20, cfl = 4", sets={"physics.viscous": "null", "discretization.resolution": 20,
                                                          "time.cfl": 4.0, **SPARSE}),
    Cell("combined", "c0 = 5 max|u|, cfl = 3", sets={"fluid.c0": c0_for(5), "time.cfl": 3.0, **SPARSE}),
    Cell("combined", "inviscid, L/dx = 8, c0 = 1 max|u|, cfl = 4",
         sets={"physics.viscous": "null", "discretization.resolution": 8, "fluid.c0": c0_for(1), "time.cfl": 4.0,
               **SPARSE}),  # steps of 0.2/A0: RK4 adds 8e-6 E(0), which the energy check catches
    # with a body force: the rotating patch, E includes the radial potential
    Cell("body force", "rotating patch, R/dx = 10", case=ROTATING, expect="stable"),
    Cell("body force", "rotating patch, cfl = 4", case=ROTATING,
         sets={"time.cfl": 4.0, "output.every": 0.5, "time.t_end": 1.0}),
]

DEGENERATE = ["one particle", "two coincident particles at rest", "two coincident particles, opposite velocities",
              "empty scene"]


@dataclass
class Result:
    group: str
    label: str
    settings: str
    exit_code: int | None  # None: timed out (a hang)
    status: str
    message: str
    frames: int = 0
    t_reached: float = 0.0
    steps: int = 0
    finite: bool = True
    ek_ratio: float = math.nan  # E_k(end) / E_k(0)
    e_ratio: float = math.nan  # E(end) / E(0)
    worst_rise: float = math.nan  # largest frame-to-frame growth of E, over E(0)
    ek_rise: float = math.nan  # largest frame-to-frame growth of E_k, over E_k(0)
    ee_max: float = math.nan  # largest elastic energy E_e, over E_k(0): what E_k may win back
    courant: float = math.nan  # the mean step as an acoustic number, dt (c0 + max|u(0)|) / h
    viscous_number: float = math.nan  # and as a viscous number, dt nu / h^2
    wall_s: float = 0.0
    stderr: str = ""
    expect: str = "either"
    known_issue: str = ""

    @property
    def check(self) -> str:
        return next((c for c in CHECKS if self.message.startswith(c)), "")

    @property
    def verdict(self) -> str:
        if self.exit_code is None:
            return "HANG"
        if "Traceback" in self.stderr:
            return "TRACEBACK"
        if not self.finite:
            return "NaN WRITTEN"
        if self.exit_code == 0 and self.status == "completed":
            # NaN (fewer than two frames with energy) passes: nothing to compare
            grew = self.worst_rise > ENERGY_TOL or self.ek_rise > self.ee_max + ENERGY_TOL
            return "ENERGY GREW" if grew else "stable"
        if self.exit_code == 3 and self.status == "diverged" and self.check:
            return "diverged (detected)"
        return f"FAIL (exit {self.exit_code}, {self.status})"

    @property
    def passed(self) -> bool:
        """Stable or detected, and as the cell expects where it expects one of them."""
        wanted = {"stable": ("stable",), "diverged": ("diverged (detected)",)}.get(
            self.expect, ("stable", "diverged (detected)"))
        return self.verdict in wanted


def _energies(snaps, attrs: dict, beta: float | None):
    """(E_k, E, E_e) per snapshot: E = E_k + E_e (+ E_g)."""
    rho, v, x = snaps["rho"].values, snaps["v"].values, snaps["x"].values
    rho0, c0 = float(attrs["rho0"]), float(attrs["c0"])
    m = rho[0] * float(attrs["dx"]) ** int(attrs["dim"])
    ek = 0.5 * np.sum(m[None, :, None] * v * v, axis=(1, 2))
    ee = c0**2 * np.sum(m[None, :] * (np.log(rho / rho0) + rho0 / rho - 1.0), axis=1)
    e = ek + ee
    if beta:
        e = e + 0.5 * beta**2 * np.sum(m[None, :, None] * x * x, axis=(1, 2))
    return ek, e, ee


def summarise(path: Path, beta: float | None = None) -> dict:
    """Status, frames and energy figures of a run's dataset."""
    import xarray as xr
    import yaml

    with xr.open_dataset(path) as ds:
        case = yaml.safe_load(ds.attrs["case"])
        ds.attrs["rho0"], ds.attrs["c0"] = case["fluid"]["rho0"], case["fluid"]["c0"]
        finite = all(bool(np.isfinite(ds[name].values).all()) for name in ds.data_vars)
        out = {"status": ds.attrs["status"], "message": ds.attrs["message"], "frames": int(ds.sizes["time"]),
               "t_reached": float(ds.attrs["t_reached"]), "steps": int(ds.attrs["steps"]), "finite": finite}
        snaps = snapshots(ds)
        if out["steps"] and snaps is not None:
            dt, h = out["t_reached"] / out["steps"], float(ds.attrs["h"])
            vmax = float(np.sqrt((snaps["v"].values[0] ** 2).sum(axis=-1)).max())
            out.update(courant=dt * (case["fluid"]["c0"] + vmax) / h, viscous_number=dt * case["fluid"]["nu"] / h**2)
        if finite and snaps is not None and snaps.sizes["snapshot_time"] >= 2:
            forces = case["physics"].get("forces") or []
            beta = next((f.get("beta") for f in forces if isinstance(f, dict) and f.get("name") == "radial"), None)
            ek, e, ee = _energies(snaps, ds.attrs, beta)
            out.update(ek_ratio=float(ek[-1] / ek[0]), e_ratio=float(e[-1] / e[0]),
                       worst_rise=float(max(np.max(np.diff(e)), 0.0) / e[0]),
                       ek_rise=float(max(np.max(np.diff(ek)), 0.0) / ek[0]), ee_max=float(np.max(ee) / ek[0]))
    return out


def run_cell(cell: Cell, out_dir: Path, t_end: float | None = None, timeout: float = 600) -> Result:
    """One `sphflow run` of the cell, in a subprocess, summarised from its dataset."""
    sets = dict(cell.sets)
    if t_end is not None:
        sets["time.t_end"] = t_end
    out_dir.mkdir(parents=True, exist_ok=True)
    for stale in out_dir.glob("*"):
        stale.unlink()
    args = [str(SPHFLOW), "run", str(cell.case), "--out", str(out_dir)]
    for k, v in sets.items():
        args += ["--set", f"{k}={v}"]
    settings = ", ".join(f"{k}={v}" for k, v in cell.sets.items()) or "(the case as written)"
    start = time.perf_counter()
    try:
        proc = subprocess.run(args, capture_output=True, text=True, timeout=timeout, cwd=ROOT)
    except subprocess.TimeoutExpired:
        return Result(cell.group, cell.label, settings, None, "timeout", f"no result after {timeout:g} s",
                      wall_s=time.perf_counter() - start, expect=cell.expect,
                      known_issue=cell.known_issue)
    wall = time.perf_counter() - start
    found = sorted(out_dir.glob("*.nc"))
    if not found:
        return Result(cell.group, cell.label, settings, proc.returncode, "no dataset", proc.stderr.strip()[-300:],
                      wall_s=wall, stderr=proc.stderr, expect=cell.expect,
                      known_issue=cell.known_issue)
    return Result(cell.group, cell.label, settings, proc.returncode, wall_s=wall, stderr=proc.stderr,
                  expect=cell.expect, known_issue=cell.known_issue, **summarise(found[0]))


# ---------------------------------------------------------------------------------------------
# degenerate inputs, in-process


class _Scene:
    """A scene of given particles, standing in for the case's one after validation."""

    def __init__(self, inner, x, v, dx):
        self.inner, self.x, self.v, self.dx = inner, np.asarray(x, float), np.asarray(v, float), dx

    def build(self, opts, ctx):
        from sphflow.plugin import InitialState

        n, dim = self.x.shape
        rho = np.full(n, ctx.rho0)
        return InitialState(x=self.x.copy(), v=self.v.copy(), rho=rho, m=rho * self.dx**dim, dx=self.dx)

    def reference(self, opts, ctx):
        return {}

    def __getattr__(self, name):
        return getattr(self.inner, name)


def degenerate_particles(kind: str, dx: float):
    if kind == "one particle":
        return [[0.0, 0.0]], [[0.3, -0.2]]
    if kind == "two coincident particles at rest":
        return [[0.1, 0.1], [0.1, 0.1]], [[0.0, 0.0], [0.0, 0.0]]
    if kind == "two coincident particles, opposite velocities":
        return [[0.1, 0.1], [0.1, 0.1]], [[0.5, 0.0], [-0.5, 0.0]]
    if kind == "empty scene":
        return np.zeros((0, 2)), np.zeros((0, 2))
    raise ValueError(kind)


def run_degenerate(kind: str, sets: dict | None = None) -> Result:
    """The square's model with the scene's particles replaced, through Simulation.run."""
    from sphflow.model.compose import compose
    from sphflow.case.load import load_case
    from sphflow.run.simulation import Simulation

    case = load_case(SQUARE, {"time.t_end": 0.2, **(sets or {})})
    model = compose(case)
    x, v = degenerate_particles(kind, model.dx)
    model.scene = _Scene(model.scene, x, v, model.dx)
    frames = []

    def on_frame(frame, index=None):
        ek = frame.kinetic_energy()
        ee = frame.c0**2 * float(np.sum(frame.m * (np.log(frame.rho / frame.rho0) + frame.rho0 / frame.rho - 1.0)))
        finite = all(bool(np.isfinite(a).all()) for a in (frame.x, frame.v, frame.rho, frame.acc, frame.drho))
        frames.append((ek, ek + ee, finite, ee))

    start = time.perf_counter()
    outcome = Simulation(model).run(on_frame)
    wall = time.perf_counter() - start
    ek, e = (np.array([f[i] for f in frames]) for i in (0, 1))
    finite = bool(all(f[2] for f in frames) and np.isfinite(e).all())
    code = {"completed": 0, "diverged": 3, "interrupted": 130}[outcome.status]
    res = Result("degenerate", kind, "in-process, scene replaced", code, outcome.status, outcome.message,
                 frames=len(frames), t_reached=outcome.t, steps=outcome.steps, finite=finite, wall_s=wall,
                 expect="stable")
    if len(e) >= 2:
        res.worst_rise = float(max(np.max(np.diff(e)), 0.0) / e[0]) if e[0] > 0 else float(np.max(np.abs(e)))
        if e[0] > 0:
            res.ek_ratio, res.e_ratio = float(ek[-1] / ek[0]), float(e[-1] / e[0])
            res.ek_rise = float(max(np.max(np.diff(ek)), 0.0) / ek[0])
            res.ee_max = float(max(f[3] for f in frames) / ek[0])
    return res


# ---------------------------------------------------------------------------------------------
# the table


def _fmt(x: float, digits: int = 4) -> str:
    return "" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:.{digits}g}"


def markdown(results: list[Result]) -> str:
    lines = ["| group | cell | verdict | E_k(end)/E_k(0) | E(end)/E(0) | largest rise of E, / E(0) | "
             "largest rise of E_k / largest E_e, both / E_k(0) | check that fired, when | steps | "
             "mean step: acoustic / viscous number |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for r in results:
        when = f"{r.check} at t = {r.t_reached:.4g} s, step {r.steps}" if r.check and r.status == "diverged" else ""
        rise = f"{_fmt(r.ek_rise, 2)} / {_fmt(r.ee_max, 2)}" if not math.isnan(r.ek_rise) else ""
        numbers = f"{_fmt(r.courant, 3)} / {_fmt(r.viscous_number, 3)}" if not math.isnan(r.courant) else ""
        verdict = f"{r.verdict} (known issue)" if r.known_issue and not r.passed else r.verdict
        lines.append(f"| {r.group} | {r.label} | {verdict} | {_fmt(r.ek_ratio)} | {_fmt(r.e_ratio, 6)} | "
                     f"{_fmt(r.worst_rise, 2)} | {rise} | {when} | {r.steps} | {numbers} |")
    return "\n".join(lines)


def run_all(out_root: Path, t_end: float | None = None, timeout: float = 600, log=print,
            only: str = "") -> list[Result]:
    """Every cell (those whose group contains ``only``), one after the other."""
    results = []
    for i, cell in enumerate(CELLS):
        if only in cell.group:
            res = run_cell(cell, out_root / f"cell{i:02d}", t_end, timeout)
            log(f"{cell.group:12s} {cell.label:34s} {res.verdict:20s} {res.message[:100]}")
            results.append(res)
    for kind in DEGENERATE if only in "degenerate" else ():
        res = run_degenerate(kind)
        log(f"{'degenerate':12s} {kind:34s} {res.verdict:20s} {res.message[:100]}")
        results.append(res)
    return results


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--t-end", type=float, default=None,
                        help="time.t_end of every cell (default: each cell's own, 0.05 to 1 s)")
    parser.add_argument("--timeout", type=float, default=600, help="seconds before a run counts as a hang")
    parser.add_argument("--out", type=Path, default=None, help="folder for the runs (default: a temporary one)")
    parser.add_argument("--only", default="", help="run only the groups whose name contains this")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        results = run_all(args.out or Path(tmp), args.t_end, args.timeout, log=lambda s: print(s, file=sys.stderr),
                          only=args.only)
    print(markdown(results))
    failed = [r for r in results if not r.passed and not r.known_issue]
    known = [r for r in results if not r.passed and r.known_issue]
    print(f"\n{len(results)} cells: {len(results) - len(failed) - len(known)} stable or detected as expected, "
          f"{len(known)} known issue(s), {len(failed)} failed", file=sys.stderr)
    for r in known:
        print(f"known issue: {r.group} / {r.label}: {r.known_issue}", file=sys.stderr)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
