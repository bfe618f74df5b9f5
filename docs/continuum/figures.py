#!/usr/bin/env python3
"""The figures of docs/continuum.md: SPH energy histories and outlines against the continuum.

    python docs/continuum/figures.py RUN.nc [RUN.nc ...] [--outline RUN.nc]

Writes docs/figures/continuum_stretch_energy.png (E_k / E_k0 and the relative gap of each run)
and docs/figures/continuum_stretch_outline.png (the particles of --outline at t A0 = 0.5 and 1
on the continuum's free surface).
"""
from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import xarray as xr
import yaml
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from sphflow.io.output import snapshots

DOCS = Path(__file__).resolve().parents[1]


def label(ds: xr.Dataset) -> str:
    case = yaml.safe_load(ds.attrs["case"])
    d = case["discretization"]
    words = [f"L/dx = {d['resolution']}", f"h/dx = {d['h_over_dx']:.3g}", f"c0 = {case['fluid']['c0']:g}"]
    if case["physics"]["density_diffusion"]["kind"] != "none":
        words.append(case["physics"]["density_diffusion"]["kind"])
    return ", ".join(words)


def energy_figure(runs: list[Path], ref: xr.Dataset, out: Path) -> None:
    fig = Figure(figsize=(7, 6.5), layout="constrained")
    FigureCanvasAgg(fig)
    top, bottom = fig.subplots(2, 1, sharex=True)
    e0 = float(ref.kinetic_energy[0])
    top.plot(ref.time, ref.kinetic_energy / e0, "k-", lw=2, label="continuum (P2-P1 FEM)")
    for path in runs:
        with xr.open_dataset(path) as ds:
            ek = ds.kinetic_energy.load() / float(ds.kinetic_energy[0])  # each / its own E_k0
            top.plot(ds.time, ek, label="MG " + label(ds))
            bottom.plot(ds.time, 100 * (ek / (ref.kinetic_energy.interp(time=ds.time) / e0) - 1), label="MG " + label(ds))
    top.set_ylabel("E_k / E_k0")
    top.legend(fontsize=7)
    bottom.set_ylabel("E_k / E_k,ref - 1 [%] (each / own E_k0)")
    bottom.set_xlabel("t A0")
    bottom.axhline(0, color="k", lw=0.5)
    fig.savefig(out, dpi=110)


def outline_figure(run: Path, ref: xr.Dataset, out: Path) -> None:
    fig = Figure(figsize=(7, 3.2), layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(1, 2, sharey=True)
    with xr.open_dataset(run) as ds:
        for ax, t in zip(axes, (0.5, 1.0)):
            x = snapshots(ds).x.sel(snapshot_time=t, method="nearest").values
            ax.plot(x[:, 0], x[:, 1], ".", ms=1.0, color="tab:blue", label="SPH particles, " + label(ds))
            ox, oy = ref.outline_x.sel(time=t).values, ref.outline_y.sel(time=t).values
            for sx, sy in ((1, 1), (-1, 1), (1, -1), (-1, -1)):
                ax.plot(sx * ox, sy * oy, "k-", lw=1, label="continuum free surface" if sx == sy == 1 else None)
            ax.set_aspect("equal")
            ax.set_title(f"t A0 = {t:g}")
            ax.set_xlabel("x / L")
        axes[0].set_ylabel("y / L")
        axes[0].legend(fontsize=6, loc="upper left")
    fig.savefig(out, dpi=130)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+", type=Path)
    parser.add_argument("--outline", type=Path)
    parser.add_argument("--reference", type=Path, default=DOCS / "data" / "stretch_continuum.nc")
    args = parser.parse_args()
    ref = xr.open_dataset(args.reference).load()
    energy_figure(args.runs, ref, DOCS / "figures" / "continuum_stretch_energy.png")
    print(DOCS / "figures" / "continuum_stretch_energy.png")
    if args.outline:
        outline_figure(args.outline, ref, DOCS / "figures" / "continuum_stretch_outline.png")
        print(DOCS / "figures" / "continuum_stretch_outline.png")


if __name__ == "__main__":
    main()
