#!/usr/bin/env python3
"""Print the standing-wave tables (issue 14) from the runs of its sweeps.

    sphflow sweep cases/sweeps/standing_wave.yaml            --out sweeps/wave
    sphflow sweep cases/sweeps/standing_wave_fine.yaml       --out sweeps/wave_fine
    sphflow sweep cases/sweeps/standing_wave_neighbours.yaml --out sweeps/wave_neighbours
    sphflow sweep cases/sweeps/standing_wave_anomaly.yaml    --out sweeps/wave_anomaly
    sphflow sweep cases/sweeps/standing_wave_diffusion.yaml  --out sweeps/wave_diffusion
    sphflow sweep cases/sweeps/standing_wave_h16.yaml        --out sweeps/wave_h16
    python docs/validation_wave.py sweeps/wave sweeps/wave_fine sweeps/wave_neighbours sweeps/wave_anomaly \
        sweeps/wave_diffusion sweeps/wave_h16

Every completed *.nc below the folders is read. Each run's energy decay rate is fitted after
t = START three ways and divided by the exact linear rate (standing_wave_reference, recorded as
reference_energy_decay_rate): from the mode amplitude B(t) (fit_decay), from the mode energy
M (B^2 + (dB/dt)^2 / omega^2) / 2 and from the mechanical energy relative to rest (both as
E0 exp(-rate t) (1 + alpha cos 2 omega t + beta sin 2 omega t), the form of the exact mode's).
"""
from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import xarray as xr
import yaml

from sphflow.analysis.decay import fit_decay, fit_energy_decay

START = 0.4  # s: after the start-up of the initial-value problem
BASE = {"c0": 22.15, "cfl": 0.5, "integrator": "rk4", "diffusion": None, "amplitude": 0.005, "layers": None,
        "bottom": "no_slip", "depth": 0.5, "t_end": 4.0}


def runs(folders):
    """(case dict, dataset) of every completed run below the folders, each run once."""
    seen = set()
    for folder in folders:
        for path in sorted(Path(folder).rglob("*.nc")):
            if path.name == "sweep.nc" or path.name in seen:
                continue
            ds = xr.open_dataset(path)
            if ds.attrs.get("status") == "completed":
                seen.add(path.name)
                yield yaml.safe_load(ds.attrs["case"]), ds


def setting(case):
    """What differs from the base case besides operator, nu, resolution and h/dx."""
    dd = case["physics"].get("density_diffusion")
    now = {"c0": case["fluid"]["c0"], "cfl": case["time"].get("cfl", 0.5),
           "integrator": case["time"]["integrator"] if isinstance(case["time"]["integrator"], str)
           else case["time"]["integrator"]["name"], "diffusion": dd["name"] if isinstance(dd, dict) else dd,
           "amplitude": case["scene"].get("amplitude", 0.005), "layers": case["scene"].get("wall_layers"),
           "bottom": case["scene"].get("bottom", "no_slip"), "depth": case["scene"].get("depth", 0.5),
           "t_end": case["time"]["t_end"]}
    return ", ".join(f"{k} {v}" for k, v in now.items() if v != BASE[k]) or "-"


def fits(ds):
    t, omega, exact = ds.time.values, float(ds.attrs["reference_frequency"]), float(ds.attrs["reference_energy_decay_rate"])
    mode = fit_decay(t, ds.mode_amplitude.values, omega, start=START)
    out = {"exact": exact, "mode": mode.rate, "residual": mode.residual, "omega": mode.omega / omega}
    for name in ("mode_energy", "wave_energy"):
        out[name] = fit_energy_decay(t, ds[name].values, omega, start=START) if name in ds else float("nan")
    return out


def label(case, ds):
    return (case["physics"]["viscous"], round(float(ds.attrs["reference_wave_reynolds"])), setting(case),
            case["discretization"]["h_over_dx"], case["discretization"]["resolution"])


def rate_table(found):
    print(f"\n### Energy decay rate over the exact linear rate (fitted after t = {START} s)\n")
    print("| operator | Re_w | setting | h/dx | lambda/dx | exact 1/s | B(t) fit | extra 1/s | mode energy fit | "
          "mechanical energy fit | mode_energy_error end / max | fit residual | wall s |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for case, ds in sorted(found, key=lambda r: label(*r)):
        v, re, what, hdx, res = label(case, ds)
        f = fits(ds)
        err = ds.mode_energy_error.values if "mode_energy_error" in ds else np.array([np.nan])
        print(f"| {v} | {re} | {what} | {hdx:.4g} | {res} | {f['exact']:.5f} | {f['mode'] / f['exact']:.3f} | "
              f"{f['mode'] - f['exact']:+.4f} | {f['mode_energy'] / f['exact']:.3f} | {f['wave_energy'] / f['exact']:.3f} | "
              f"{err[-1]:+.3f} / {np.nanmax(np.abs(err)):.3f} | {f['residual']:.4f} | {float(ds.attrs['wall_time_s']):.0f} |")


def pivot(found):
    """Operator x Re x resolution of the base setting and h/dx = 4/3: the B(t) fit over exact,
    its excess over exact, and Morris over MG."""
    cells = {}
    for case, ds in found:
        v, re, what, hdx, res = label(case, ds)
        if what == "-" and abs(hdx - 4 / 3) < 1e-9:
            cells[v, re, res] = (fits(ds)["mode"], float(ds.attrs["reference_energy_decay_rate"]))
    resolutions = sorted({k[2] for k in cells})
    head = " | ".join(f"lambda/dx = {r}" for r in resolutions)

    def table(title, rows, cell):
        print(f"\n### {title}\n")
        print(f"| operator | Re_w | {head} |")
        print("|---|---|" + "---|" * len(resolutions))
        for v, re in rows:
            print(f"| {v} | {re} | " + " | ".join(cell(v, re, r) for r in resolutions) + " |")

    def get(v, re, r, f):
        return f(*cells[v, re, r]) if (v, re, r) in cells else None

    rows = sorted({k[:2] for k in cells})
    table("Measured over exact energy decay rate (B(t) fit after 0.4 s), h/dx = 4/3", rows,
          lambda v, re, r: "-" if get(v, re, r, lambda m, e: m) is None else f"{get(v, re, r, lambda m, e: m / e):.3f}")
    table("Measured minus exact energy decay rate [1/s]", rows,
          lambda v, re, r: "-" if get(v, re, r, lambda m, e: m) is None else f"{get(v, re, r, lambda m, e: m - e):+.4f}")

    def ratio(v, re, r):
        mg, morris = get("monaghan_gingold", re, r, lambda m, e: m), get("morris", re, r, lambda m, e: m)
        return "-" if mg is None or morris is None else f"{morris / mg:.3f}"

    table("Morris over MG (B(t) fit)", sorted({("morris / MG", k[1]) for k in cells}), ratio)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folders", nargs="+", type=Path)
    found = [(c, ds) for c, ds in runs(parser.parse_args().folders) if c["scene"]["name"] == "standing_wave"]
    pivot(found)
    rate_table(found)


if __name__ == "__main__":
    main()
