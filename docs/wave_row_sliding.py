#!/usr/bin/env python3
"""Where the standing wave's extra decay goes, from runs with particle snapshots (issue 14).

    sphflow run cases/standing_wave.yaml --out runs/snap --set name=snap40 --set fluid.nu=3.96994e-5 \
        --set time.t_end=2.0 --set output.snapshots=true --set output.snapshot_every=0.1 \
        --set discretization.h_over_dx=1.3333333333333333   # the case file ships 1.6, where it is absent
    (and name=snap20 with discretization.resolution=20, name=snap20c44 adding fluid.c0=44.3)
    python docs/wave_row_sliding.py runs/snap/snap40.nc runs/snap/snap20.nc runs/snap/snap20c44.nc

For each snapshot: the mode amplitude B (velocity projected on the scene's mode shape s), the
kinetic energy of what is left, v - B s, the lowest fluid pressure, and the rows sliding against
each other: the rms over interior rows of the row-to-row second difference of the sin kx
coefficient of u (a smooth profile gives (k dx)^2 / 4 of its size there, 0.6 mm/s at t = 0 for
lambda/dx = 20).
"""
import argparse

import numpy as np
import xarray as xr
import yaml

from sphflow.io.output import snapshots
from sphflow_std.scenes.standing_wave import SCENE


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("files", nargs="+")
    for path in parser.parse_args().files:
        ds = xr.open_dataset(path)
        scene = yaml.safe_load(ds.attrs["case"])["scene"]
        opts = SCENE.options(**{k: v for k, v in scene.items() if k != "name"})
        k, depth, res = 2 * np.pi / opts.wavelength, opts.depth, yaml.safe_load(ds.attrs["case"])["discretization"]["resolution"]
        dx, rows = opts.wavelength / res, round(opts.depth * res / opts.wavelength)
        mass = None
        print(f"\n{path}: t | B [mm/s] | KE of v - B s [mJ/m] | min p [Pa] | row sliding [mm/s]")
        snaps = snapshots(ds)
        for i in range(snaps.sizes["snapshot_time"]):
            x = snaps.x.values[i]
            fluid = x[:, 1] > -depth
            x, v, p = x[fluid], snaps.v.values[i][fluid], snaps.p.values[i][fluid]
            mass = snaps.rho.values[i][fluid] * dx * dx if mass is None else mass  # masses of the start
            s = SCENE.mode_shape(opts, None, x, 0.0)
            b = np.sum(mass[:, None] * v * s) / np.sum(mass[:, None] * s * s)
            rest = 0.5 * np.sum(mass[:, None] * (v - b * s) ** 2)
            row = np.clip(np.rint(-x[:, 1] / dx - 0.5).astype(int), 0, rows - 1)
            u1 = np.array([2 * np.mean(v[row == j, 0] * np.sin(k * x[row == j, 0])) for j in range(rows)])
            sliding = np.sqrt(np.mean((u1[1:-1] - 0.5 * (u1[:-2] + u1[2:])) ** 2))
            print(f"{float(snaps.snapshot_time[i]):.1f} | {b * 1e3:+6.1f} | {rest * 1e3:6.3f} | {p.min():6.0f} | {sliding * 1e3:5.2f}")


if __name__ == "__main__":
    main()
