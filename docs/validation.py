#!/usr/bin/env python3
"""Regenerate every figure, table and data file of docs/validation.md from two sweeps.

    sphflow sweep cases/sweeps/validation_stretch.yaml  --out sweeps/validation_stretch
    sphflow sweep cases/sweeps/rotating_resolution.yaml --out sweeps/rotating_resolution
    python docs/validation.py [--stretch sweeps/validation_stretch] [--rotating sweeps/rotating_resolution]

Writes docs/figures/fig4_rotating_dEk_dt.png, fig7_stretch_dEk_dt.png, fig7_stretch_Ek_error.png,
docs/data/*.csv (the series behind the figures), and prints the report's tables as markdown.

The stretching square has no exact solution after t = 0. Its reference E_k(t) is the
Richardson extrapolation of the MG series at the three finest resolutions, with the order
observed at each time; its error bar is the spread between that and the first-order (p = 1)
extrapolation, which brackets it. The rotating patch is compared with its exact 1D solution.
"""
from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import xarray as xr
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

DOCS = Path(__file__).resolve().parent
MG, MORRIS = "monaghan_gingold", "morris"


def figure(nrows=1):
    fig = Figure(figsize=(7, 3.6 * nrows), layout="constrained")
    FigureCanvasAgg(fig)
    return fig, fig.subplots(nrows, 1, squeeze=False)[:, 0]


def richardson(ek: xr.DataArray) -> tuple[xr.DataArray, xr.DataArray, xr.DataArray]:
    """Reference E_k(t) from the three finest resolutions (refinement ratio 2), its error bar
    and the observed order. Where the differences do not shrink monotonically the order is
    taken as 1 (the scheme's first order at fixed h/dx)."""
    coarse, mid, fine = (ek.isel(resolution=k) for k in (-3, -2, -1))
    d1, d2 = mid - coarse, fine - mid
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = d1 / d2
        order = xr.where((ratio > 1.0) & np.isfinite(ratio), np.log2(ratio), 1.0)
    extrapolated = fine + d2 / (2.0**order - 1.0)
    first_order = fine + d2
    return extrapolated, np.abs(extrapolated - first_order), order


def stretch(sweep: Path, tables: list[str]) -> None:
    ds = xr.open_dataset(sweep / "sweep.nc")
    ds = ds.sel(time=ds.time[np.isfinite(ds.kinetic_energy.sel(viscous=MG)).all("resolution")])
    res = ds.resolution.values
    ek = ds.kinetic_energy
    ek0 = ek.isel(time=0)
    exact0 = ds.reference_dEk_dt_0.sel(viscous=MG, resolution=res[-1])
    ref, bar, order = richardson(ek.sel(viscous=MG))
    ref_rate = ref.differentiate("time")

    # figure 7 top: dEk/dt histories, normalised by E_k(0)
    fig, (ax,) = figure()
    fine = dict(resolution=res[-1])
    for v, style in ((MG, "-"), (MORRIS, "--")):
        ax.plot(ds.time, ds.viscous_power.sel(viscous=v, **fine) / ek0.sel(viscous=v, **fine), style,
                label=f"{v}, P_V, L/dx = {res[-1]}")
    ax.plot(ref.time, ref_rate / ref.isel(time=0), "k-.", label="reference (Richardson, MG)")
    ax.plot([0], [float(exact0 / ref.isel(time=0))], "k*", ms=10, label="exact at t = 0: -48/Re")
    ax.set(xlabel="t A0", ylabel="(dE_k/dt) / E_k(0)  [A0]", title="Stretching square: dissipation (paper fig. 7 top)")
    ax.legend(fontsize="small")
    fig.savefig(DOCS / "figures" / "fig7_stretch_dEk_dt.png", dpi=120)

    # figure 7 bottom: relative E_k error of MG against the reference, per resolution
    fig, (ax,) = figure()
    err = np.abs(ek.sel(viscous=MG) - ref) / ref
    for r in res:
        ax.semilogy(ds.time[1:], err.sel(resolution=r)[1:], label=f"L/dx = {r}")
    ax.fill_between(ds.time[1:], 1e-5, (bar / ref)[1:], color="0.85", label="reference error bar")
    ax.set(xlabel="t A0", ylabel="|E_k - E_k,ref| / E_k,ref", title="Stretching square: MG energy error (paper fig. 7 bottom)")
    ax.legend(fontsize="small")
    fig.savefig(DOCS / "figures" / "fig7_stretch_Ek_error.png", dpi=120)

    rows = ["| L/dx | MG P_V(0)/exact - 1 | Morris P_V(0)/exact | MG E_k(1)/E_k0 | Morris E_k(1)/E_k0 "
            "| MG E_k error at t A0 = 1 | MG max E_k error over [0, 1] | wall MG, Morris [s] |",
            "|---|---|---|---|---|---|---|---|"]
    for r in res:
        c = dict(resolution=r)
        pv = lambda v: float(ds.viscous_power.sel(viscous=v, **c).isel(time=0) / exact0)
        e1 = lambda v: float(ek.sel(viscous=v, **c).isel(time=-1) / ek0.sel(viscous=v, **c))
        rows.append(f"| {r} | {100 * (pv(MG) - 1):+.2f}% | {pv(MORRIS):.3f} | {e1(MG):.4f} | {e1(MORRIS):.4f} "
                    f"| {100 * float(err.sel(**c).isel(time=-1)):.2f}% | {100 * float(err.sel(**c).max()):.2f}% "
                    f"| {float(ds.wall_time_s.sel(viscous=MG, **c)):.0f}, {float(ds.wall_time_s.sel(viscous=MORRIS, **c)):.0f} |")
    e_end = err.isel(time=-1)
    observed = np.polyfit(np.log(1.0 / res[1:]), np.log(e_end.values[1:]), 1)[0]
    tables.append("Stretching square (reference E_k(1)/E_k0 = "
                  f"{float(ref.isel(time=-1) / ref.isel(time=0)):.4f} ± {float(bar.isel(time=-1) / ref.isel(time=0)):.4f}, "
                  f"Richardson order at t A0 = 1: {float(order.isel(time=-1)):.2f}; observed order of the MG E_k error "
                  f"at t A0 = 1 over L/dx >= {res[1]}: {observed:.2f})\n\n" + "\n".join(rows))
    xr.Dataset({
        "Ek_MG": ek.sel(viscous=MG), "Ek_Morris": ek.sel(viscous=MORRIS),
        "PV_MG": ds.viscous_power.sel(viscous=MG), "PV_Morris": ds.viscous_power.sel(viscous=MORRIS),
    }).to_dataframe().unstack("resolution").to_csv(DOCS / "data" / "stretch_energy.csv", float_format="%.8g")
    xr.Dataset({"Ek_reference": ref, "Ek_reference_error_bar": bar, "richardson_order": order}).to_dataframe().to_csv(
        DOCS / "data" / "stretch_reference.csv", float_format="%.8g")


def rotating(sweep: Path, tables: list[str]) -> None:
    ds = xr.open_dataset(sweep / "sweep.nc")
    res = ds.resolution.values
    fine = dict(resolution=res[-1])
    fig, (ax,) = figure()
    for v, style in ((MG, "-"), (MORRIS, "--")):
        ax.plot(ds.time, ds.viscous_power.sel(viscous=v, **fine), style, label=f"{v}, P_V, R/dx = {res[-1]}")
    ax.plot(ds.time, ds.dEk_dt_exact.sel(viscous=MG, **fine), "k-.", label="exact: -int 2 mu D:D")
    ax.plot(ds.time, ds.morris_rate_exact.sel(viscous=MG, **fine), "k:", label="Morris limit on the exact field")
    ax.set(xlabel="t [s]", ylabel="dE_k/dt / rho0  [W m-1 per kg m-3]", title="Rotating patch: dissipation (paper fig. 4)")
    ax.legend(fontsize="small")
    fig.savefig(DOCS / "figures" / "fig4_rotating_dEk_dt.png", dpi=120)

    rows = ["| R/dx | particles | MG P_V error at t = 0 | MG max |P_V error| over the run | Morris P_V(0)/exact (theory 3.391) "
            "| Morris P_V / its own-field limit, max deviation | MG E_k error at the end | MG angular momentum drift "
            "| wall MG, Morris [s] |", "|---|---|---|---|---|---|---|---|---|"]
    for r in res:
        mg, mo = ds.sel(viscous=MG, resolution=r), ds.sel(viscous=MORRIS, resolution=r)
        L = mg.angular_momentum
        rows.append(
            f"| {r} | {int(mg.n_particles)} | {100 * float(mg.viscous_power_error[0]):+.2f}% "
            f"| {100 * float(np.abs(mg.viscous_power_error).max()):.2f}% "
            f"| {float(mo.viscous_power[0] / mo.dEk_dt_exact[0]):.3f} "
            f"| {100 * float(np.abs(mo.viscous_power / mo.dissipation_mu_gradu2 - 1).max()):.2f}% "
            f"| {100 * float(mg.kinetic_energy_error[-1]):+.2f}% | {float(np.abs(L / L[0] - 1).max()):.1e} "
            f"| {float(mg.wall_time_s):.0f}, {float(mo.wall_time_s):.0f} |")
    tables.append("Rotating patch\n\n" + "\n".join(rows))
    ds[["viscous_power", "dEk_dt_exact", "morris_rate_exact", "kinetic_energy", "kinetic_energy_exact",
        "angular_momentum"]].to_dataframe().unstack(["viscous", "resolution"]).to_csv(
        DOCS / "data" / "rotating_energy.csv", float_format="%.8g")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--stretch", type=Path, default=Path("sweeps/validation_stretch"))
    ap.add_argument("--rotating", type=Path, default=Path("sweeps/rotating_resolution"))
    a = ap.parse_args()
    (DOCS / "figures").mkdir(exist_ok=True)
    (DOCS / "data").mkdir(exist_ok=True)
    tables: list[str] = []
    stretch(a.stretch, tables)
    rotating(a.rotating, tables)
    print("\n\n".join(tables))


if __name__ == "__main__":
    main()
