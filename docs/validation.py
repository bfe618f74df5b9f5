#!/usr/bin/env python3
"""Regenerate every figure, table and data file of docs/validation.md from two sweeps.

    sphflow sweep cases/sweeps/validation_stretch.yaml       --out sweeps/validation_stretch
    sphflow sweep cases/sweeps/validation_stretch_delta.yaml --out sweeps/validation_stretch_delta
    sphflow sweep cases/sweeps/rotating_resolution.yaml      --out sweeps/rotating_resolution
    python docs/validation.py [--stretch DIR] [--delta DIR] [--rotating DIR]

Writes docs/figures/fig4_rotating_dEk_dt.png, fig7_stretch_dEk_dt.png, fig7_stretch_Ek_error.png,
docs/data/*.csv (the series behind the figures), and prints the report's tables as markdown.

The stretching square has no exact solution after t = 0. Its reference E_k(t) is the
Richardson extrapolation of the MG series at the three finest resolutions (see ``richardson``
for the order and the error bar). The rotating patch is compared with its exact 1D solution.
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
    and the order used.

    Where the differences shrink monotonically the observed order p = log2(d1/d2) is used,
    clipped to [0.5, 3] (a near-zero d2 would otherwise extrapolate without bound), and the
    error bar is the distance to the first-order (p = 1) extrapolation. Where they do not
    (early times, when the resolutions differ by round-off-sized amounts of either sign) the
    finest run is the reference and |d1| + |d2| its error bar."""
    coarse, mid, fine = (ek.isel(resolution=k).drop_vars("resolution") for k in (-3, -2, -1))
    d1, d2 = mid - coarse, fine - mid
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = d1 / d2
    monotone = (ratio > 1.0) & np.isfinite(ratio)
    order = xr.where(monotone, np.log2(ratio.where(monotone, 2.0)).clip(0.5, 3.0), np.nan)
    extrapolated = xr.where(monotone, fine + d2 / (2.0 ** order.fillna(1.0) - 1.0), fine)
    bar = xr.where(monotone, np.abs(extrapolated - (fine + d2)), np.abs(d1) + np.abs(d2))
    return extrapolated, bar, order


def stretch(sweep: Path, tables: list[str]) -> xr.DataArray:
    ds = xr.open_dataset(sweep / "sweep.nc")
    recorded = np.isfinite(ds.kinetic_energy.sel(viscous=MG)).all("resolution").values
    ds = ds.isel(time=np.flatnonzero(recorded))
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
    ds[["kinetic_energy", "viscous_power"]].to_dataframe().unstack(["viscous", "resolution"]).to_csv(
        DOCS / "data" / "stretch_energy.csv", float_format="%.8g")
    xr.Dataset({"Ek_reference": ref, "Ek_reference_error_bar": bar, "richardson_order": order}).drop_vars(
        "viscous", errors="ignore").to_dataframe().to_csv(
        DOCS / "data" / "stretch_reference.csv", float_format="%.8g")
    return ref


def rotating(sweep: Path, tables: list[str]) -> None:
    ds = xr.open_dataset(sweep / "sweep.nc")
    res = ds.resolution.values
    fine = dict(resolution=res[-1])
    fig, (ax,) = figure()
    for (layout, v), style in {("rings", MG): "C0-", ("rings", MORRIS): "C1--", ("lattice", MG): "C0:"}.items():
        ax.plot(ds.time, ds.viscous_power.sel(layout=layout, viscous=v, **fine), style, lw=1.5 if layout == "rings" else 1,
                label=f"{v}, P_V, {layout}, R/dx = {res[-1]}")
    exact = ds.sel(layout="rings", viscous=MG, **fine)
    ax.plot(ds.time, exact.dEk_dt_exact, "k-.", label="exact: -int 2 mu D:D")
    ax.plot(ds.time, exact.morris_rate_exact, "k:", label="Morris limit on the exact field")
    ax.set(xlabel="t [s]", ylabel="dE_k/dt / rho0  [W m-1 per kg m-3]", title="Rotating patch: dissipation (paper fig. 4)")
    ax.legend(fontsize="small")
    fig.savefig(DOCS / "figures" / "fig4_rotating_dEk_dt.png", dpi=120)

    rows = ["| layout | R/dx | particles | MG P_V error at t = 0 | MG max |P_V error| | Morris P_V(0)/exact (theory 3.391) "
            "| Morris P_V / its own-field limit, max deviation | MG E_k error at the end | MG angular momentum drift "
            "| wall MG, Morris [s] |", "|---|---|---|---|---|---|---|---|---|---|"]
    for layout in ds.layout.values:
        for r in res:
            mg, mo = (ds.sel(layout=layout, viscous=v, resolution=r) for v in (MG, MORRIS))
            L = mg.angular_momentum
            rows.append(
                f"| {layout} | {r} | {int(mg.n_particles)} | {100 * float(mg.viscous_power_error[0]):+.2f}% "
                f"| {100 * float(np.abs(mg.viscous_power_error).max()):.2f}% "
                f"| {float(mo.viscous_power[0] / mo.dEk_dt_exact[0]):.3f} "
                f"| {100 * float(np.abs(mo.viscous_power / mo.dissipation_mu_gradu2 - 1).max()):.2f}% "
                f"| {100 * float(mg.kinetic_energy_error[-1]):+.2f}% | {float(np.abs(L / L[0] - 1).max()):.1e} "
                f"| {float(mg.wall_time_s):.0f}, {float(mo.wall_time_s):.0f} |")
    tables.append("Rotating patch, t in [0, 20] s\n\n" + "\n".join(rows))
    ds[["viscous_power", "dEk_dt_exact", "morris_rate_exact", "kinetic_energy", "kinetic_energy_exact",
        "angular_momentum"]].to_dataframe().unstack(["layout", "viscous", "resolution"]).to_csv(
        DOCS / "data" / "rotating_energy.csv", float_format="%.8g")


def delta(sweep: Path, reference: xr.DataArray, tables: list[str]) -> None:
    """E_k(1) with delta-SPH against the (delta = 0) Richardson reference."""
    ds = xr.open_dataset(sweep / "sweep.nc")
    ek = ds.kinetic_energy
    end = ek.isel(time=-1) / ek.isel(time=0)
    ref_end = float(reference.isel(time=-1) / reference.isel(time=0))
    rows = ["| L/dx | E_k(1)/E_k0, delta = 0.1 | error against the reference |", "|---|---|---|"]
    for r in ds.resolution.values:
        e = float(end.sel(resolution=r))
        rows.append(f"| {r} | {e:.4f} | {100 * (e / ref_end - 1):+.2f}% |")
    tables.append("Stretching square, MG with delta-SPH (Molteni-Colagrossi, delta = 0.1)\n\n" + "\n".join(rows))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--stretch", type=Path, default=Path("sweeps/validation_stretch"))
    ap.add_argument("--delta", type=Path, default=Path("sweeps/validation_stretch_delta"))
    ap.add_argument("--rotating", type=Path, default=Path("sweeps/rotating_resolution"))
    a = ap.parse_args()
    (DOCS / "figures").mkdir(exist_ok=True)
    (DOCS / "data").mkdir(exist_ok=True)
    tables: list[str] = []
    reference = stretch(a.stretch, tables)
    delta(a.delta, reference, tables)
    rotating(a.rotating, tables)
    print("\n\n".join(tables))


if __name__ == "__main__":
    main()
