#!/usr/bin/env python3
"""Print the tables of docs/validation/taylor_green.md, channels.md and cavity.md from the runs of
the wall and periodic cases.

    sphflow sweep cases/sweeps/taylor_green.yaml --out sweeps/taylor_green   (or single runs)
    sphflow sweep cases/sweeps/couette.yaml      --out sweeps/couette
    sphflow sweep cases/sweeps/cavity.yaml       --out sweeps/cavity
    python docs/validation_walls.py sweeps/taylor_green sweeps/couette sweeps/cavity

Every *.nc below the given folders is read; runs are told apart by the case each one records
(operator, resolution, density diffusion, c0, h/dx). Errors are against the exact solutions
(Taylor-Green, Couette) or Ghia et al. 1982 (cavity), with the operators' lattice factors of
tests/lattice_sums.py beside them.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
import xarray as xr
import yaml

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
from lattice_sums import KNOWN, shear_factor, taylor_green_factor  # noqa: E402

from sphflow_std.scenes.centrelines import ghia_deviation  # noqa: E402
from sphflow_std.scenes.channel_reference import CouetteStartup  # noqa: E402


def runs(folders):
    """(case dict, open dataset) of every completed run below the folders."""
    for folder in folders:
        for path in sorted(Path(folder).rglob("*.nc")):
            ds = xr.open_dataset(path)
            if ds.attrs.get("status") == "completed":
                yield yaml.safe_load(ds.attrs["case"]), ds


def label(case):
    dd = case["physics"]["density_diffusion"]
    dd = dd["name"] if isinstance(dd, dict) else dd
    return (case["physics"]["viscous"], dd or "-", case["fluid"]["c0"], case["discretization"]["h_over_dx"],
            case["discretization"]["resolution"])


def at(ds, name, t):
    k = int(np.argmin(np.abs(ds.time.values - t)))
    return float(ds[name][k]) if abs(float(ds.time[k]) - t) < 1e-9 else float("nan")


def taylor_green(found):
    print("\n### Taylor-Green vortex, Re = 100\n")
    print("| operator | diffusion | c0 | h/dx | L/dx | P_V/exact - 1 at t = 0 (lattice) | rate error 0-0.1 s | "
          "E_k error 0.1 / 0.2 / 0.5 / 1 s | L2 velocity error 0.2 / 1 s | wall s |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for case, ds in sorted(found, key=lambda r: label(r[0])):
        v, dd, c0, hdx, res = label(case)
        two_b = -16 * np.pi**2 * case["fluid"]["nu"] / case["scene"].get("L", 1.0) ** 2
        ek = ds.kinetic_energy
        rate = np.log(at(ds, "kinetic_energy", 0.1) / float(ek[0])) / 0.1 / two_b - 1
        errors = " / ".join(f"{at(ds, 'kinetic_energy_error', t):+.4f}" for t in (0.1, 0.2, 0.5, 1.0))
        l2 = " / ".join(f"{at(ds, 'velocity_error_l2', t):.4f}" for t in (0.2, 1.0))
        lattice = f"{taylor_green_factor(v, hdx) - 1:+.5f}" if v in KNOWN else "-"
        print(f"| {v} | {dd} | {c0:g} | {hdx:.4g} | {res} | {float(ds.viscous_power_error[0]):+.5f} "
              f"({lattice}) | {rate:+.4f} | {errors} | {l2} | "
              f"{float(ds.attrs['wall_time_s']):.0f} |")


def couette(found):
    print("\n### Couette start-up\n")
    print("| operator | h/dx | L/dx | L2 error 0.05 / 0.1 / 0.2 s (lattice viscosity) | steady L2 error (t = 1 s) | wall s |")
    print("|---|---|---|---|---|---|")
    for case, ds in sorted(found, key=lambda r: label(r[0])):
        v, _, _, hdx, res = label(case)
        sc = case["scene"]
        exact = CouetteStartup(sc["L"], case["fluid"]["nu"], sc["U0"])
        y = (np.arange(res) + 0.5) * sc["L"] / res
        cells = []
        for t in (0.05, 0.1, 0.2):
            lattice = "-"
            if v in KNOWN:
                slow, right = exact.velocity(y, shear_factor(v, hdx) * t), exact.velocity(y, t)
                lattice = f"{np.sqrt(np.sum((slow - right)**2) / np.sum(right**2)):.4f}"
            cells.append(f"{at(ds, 'velocity_error_l2', t):.4f} ({lattice})")
        print(f"| {v} | {hdx:.4g} | {res} | {' / '.join(cells)} | {float(ds.velocity_error_l2[-1]):.5f} | "
              f"{float(ds.attrs['wall_time_s']):.0f} |")


def cavity(found):
    print("\n### Lid-driven cavity against Ghia et al. (1982), profiles averaged over t >= t_end/2\n")
    print("| Re | operator | h/dx | L/dx | table I RMS / max | table II RMS / max | wall s |")
    print("|---|---|---|---|---|---|---|")
    for case, ds in sorted(found, key=lambda r: label(r[0])):
        v, _, _, hdx, res = label(case)
        d = ghia_deviation(ds, since=0.5 * case["time"]["t_end"])
        print(f"| {float(ds.attrs['reference_reynolds']):g} | {v} | {hdx:.4g} | {res} | {d['table_I_rms']:.4f} / "
              f"{d['table_I_max']:.4f} | {d['table_II_rms']:.4f} / {d['table_II_max']:.4f} | "
              f"{float(ds.attrs['wall_time_s']):.0f} |")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folders", nargs="+", type=Path)
    found = list(runs(parser.parse_args().folders))
    by_scene = {}
    for case, ds in found:
        by_scene.setdefault(case["scene"]["name"], []).append((case, ds))
    for scene, table in (("taylor_green", taylor_green), ("couette", couette), ("lid_driven_cavity", cavity)):
        if scene in by_scene:
            table(by_scene[scene])


if __name__ == "__main__":
    main()
