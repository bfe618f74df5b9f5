"""What the analysis needs from an SPH run of the stretching square, computed from its snapshots.

Shared by the scripts of this folder. Independent of sphflow's pair loop on purpose: the MG
pair dissipation, the kernel sum and the elastic energy are re-derived here with a k-d tree
from PHYSICS.md 1.1, 2 and 3.1, so a sum that matches the run's own ``viscous_power`` checks
both.
"""
from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np
import xarray as xr
import yaml
from scipy.spatial import cKDTree

from sphflow.io.output import snapshots

E9 = math.exp(-9.0)
SIGMA_2D = 1.0 / (math.pi * (1.0 - 10.0 * E9))  # renormalised Gaussian, support 3h (PHYSICS.md 3.1)


REFERENCE = Path(__file__).resolve().parents[1] / "data" / "stretch_continuum.nc"


def runs_and_reference(doc: str) -> tuple[list[Path], xr.Dataset]:
    """The command line of the scripts here: run datasets, and --reference (the committed one by default)."""
    parser = argparse.ArgumentParser(description=doc.splitlines()[0])
    parser.add_argument("runs", nargs="+", type=Path)
    parser.add_argument("--reference", type=Path, default=REFERENCE)
    args = parser.parse_args()
    return args.runs, xr.open_dataset(args.reference).load()


class Run:
    """An SPH run dataset with snapshots, and the constants of its case."""

    def __init__(self, path):
        self.ds = xr.open_dataset(path).load()
        case = yaml.safe_load(self.ds.attrs["case"])
        self.c0, self.rho0, self.nu = case["fluid"]["c0"], case["fluid"]["rho0"], case["fluid"]["nu"]
        self.mu = self.rho0 * self.nu
        self.h, self.dx = float(self.ds.attrs["h"]), float(self.ds.attrs["dx"])
        self.eps = 0.01  # the MG default; the runs analysed here do not change it
        self.time = self.ds.time.values
        self.snaps = snapshots(self.ds)  # indexed as the frames: a snapshot at every frame
        if self.snaps is None or not np.array_equal(self.snaps.snapshot_time.values, self.time):
            raise SystemExit(f"{path}: needs a snapshot at every frame (output.snapshots: true, no snapshot_every)")
        self.mass = self.snaps.rho.values[0] * self.dx**2  # the scene's m_i = rho_i(0) dx^2
        self.E0 = float(self.ds.kinetic_energy[0])

    def frame(self, k: int):
        return self.snaps.x.values[k], self.snaps.v.values[k], self.snaps.rho.values[k]

    def elastic_energy(self, k: int) -> float:
        """sum m e(rho), e = c0^2 (ln(rho/rho0) + rho0/rho - 1): the linear EOS's internal energy."""
        rho = self.snaps.rho.values[k]
        return float(np.sum(self.mass * self.c0**2 * (np.log(rho / self.rho0) + self.rho0 / rho - 1.0)))

    def pairs(self, x):
        """Pairs i < j strictly inside 3h (as sphflow counts them, docs/singularity.md), r_ij, and
        fr with grad_i W_ij = fr r_ij."""
        i, j = cKDTree(x).query_pairs(3.0 * self.h * (1.0 - 1e-12), output_type="ndarray").T
        r = x[i] - x[j]
        return i, j, r, -2.0 * SIGMA_2D * np.exp(-(r * r).sum(axis=1) / self.h**2) / self.h**4

    def mg_dissipation(self, k: int) -> np.ndarray:
        """Each particle's share (half of each pair) of the MG viscous power, <= 0; sums to P_V."""
        x, v, rho = self.frame(k)
        vol = self.mass / rho
        i, j, r, fr = self.pairs(x)
        r2 = (r * r).sum(axis=1)
        urr = ((v[i] - v[j]) * r).sum(axis=1)
        pair = 8.0 * self.mu * vol[i] * vol[j] * fr * urr**2 / (r2 + self.eps * self.h**2)
        share = np.zeros(len(x))
        np.add.at(share, i, 0.5 * pair)
        np.add.at(share, j, 0.5 * pair)
        return share

    def kernel_sum(self, k: int) -> np.ndarray:
        """sum_j V_j W_ij (self included): 1 inside, about 1/2 on the free surface."""
        x, _, rho = self.frame(k)
        vol = self.mass / rho
        i, j, r, _ = self.pairs(x)
        w = SIGMA_2D / self.h**2 * (np.exp(-(r * r).sum(axis=1) / self.h**2) - E9)
        total = vol * SIGMA_2D / self.h**2 * (1.0 - E9)
        np.add.at(total, i, w * vol[j])
        np.add.at(total, j, w * vol[i])
        return total

    def divergence(self, k: int) -> np.ndarray:
        """The continuity equation's sum_j (u_j - u_i).grad_i W_ij V_j (= -(drho/dt)/rho without delta-SPH)."""
        x, v, rho = self.frame(k)
        vol = self.mass / rho
        i, j, r, fr = self.pairs(x)
        uw = ((v[j] - v[i]) * r).sum(axis=1) * fr  # (u_j - u_i).grad_i W_ij
        div = np.zeros(len(x))
        np.add.at(div, i, uw * vol[j])
        np.add.at(div, j, uw * vol[i])  # grad_j W_ji = -grad_i W_ij and u_i - u_j: the same sign
        return div

    def velocity_gradient(self, k: int) -> np.ndarray:
        """The renormalised SPH gradient du_a/dx_b (N, 2, 2), exact for linear fields."""
        x, v, rho = self.frame(k)
        vol = self.mass / rho
        i, j, rij, fr = self.pairs(x)
        r, gw = -rij, fr[:, None] * rij  # r_j - r_i and grad_i W_ij
        moment = np.zeros((len(x), 2, 2))
        grad = np.zeros((len(x), 2, 2))
        du = v[j] - v[i]
        np.add.at(moment, i, r[:, :, None] * gw[:, None, :] * vol[j, None, None])
        np.add.at(moment, j, r[:, :, None] * gw[:, None, :] * vol[i, None, None])  # (-r) x (-gw)
        np.add.at(grad, i, du[:, :, None] * gw[:, None, :] * vol[j, None, None])
        np.add.at(grad, j, du[:, :, None] * gw[:, None, :] * vol[i, None, None])
        return grad @ np.linalg.inv(moment)

    def volume(self, k: int) -> np.ndarray:
        return self.mass / self.snaps.rho.values[k]

    def strain_dissipation(self, k: int) -> np.ndarray:
        """Each particle's 2 mu D:D V_i on the run's own field (>= 0)."""
        grad = self.velocity_gradient(k)
        strain = 0.5 * (grad + grad.transpose(0, 2, 1))
        return 2.0 * self.mu * self.volume(k) * (strain**2).sum(axis=(1, 2))

    def bulk_dissipation(self, k: int) -> np.ndarray:
        """Each particle's mu (div u)^2 V_i: what MG's implied bulk viscosity (its interior limit
        mu lap u + 2 mu grad div u is the Newtonian mu lap u + mu grad div u plus mu grad div u)
        adds to 2 mu D:D, with div u the trace of the renormalised gradient."""
        return self.mu * self.volume(k) * np.trace(self.velocity_gradient(k), axis1=1, axis2=2) ** 2

    def mg_linear_dissipation(self, k: int) -> np.ndarray:
        """Each particle's MG share (<= 0) for the linear field u = G_i x (G_i its own renormalised
        gradient) on the run's actual particle positions: the MG quadrature error of the particle
        arrangement alone, without particle-scale velocity noise. Compare with strain_dissipation."""
        x, _, rho = self.frame(k)
        vol = self.mass / rho
        grad = self.velocity_gradient(k)
        i, j, r, fr = self.pairs(x)
        r2 = (r * r).sum(axis=1)
        share = np.zeros(len(x))
        for a, b in ((i, j), (j, i)):  # each side of a pair with its own gradient, half the pair
            rgr = np.einsum("na,nab,nb->n", r, grad[a], r)
            np.add.at(share, a, 0.5 * 8.0 * self.mu * vol[a] * vol[b] * fr * rgr**2 / (r2 + self.eps * self.h**2))
        return share

    def centre_stretch(self, k: int, radius: float = 0.1) -> float:
        """The principal stretch s (singular values s, 1/s) of the least-squares deformation
        gradient of the particles that start within ``radius`` of the centre."""
        x0, x = self.snaps.x.values[0], self.snaps.x.values[k]
        near = np.hypot(*x0.T) < radius
        F = np.linalg.lstsq(x0[near], x[near], rcond=None)[0].T
        sv = np.linalg.svd(F, compute_uv=False)
        return float(np.sqrt(sv[0] / sv[1]))

    def velocity_noise(self, k: int) -> np.ndarray:
        """u_i minus the first-order reconstruction from its neighbours, sum_j [u_j + G_j (r_i - r_j)] W_ij V_j
        / sum_j W_ij V_j (exact for a linear field, at the surface too): the particle-scale part."""
        x, v, rho = self.frame(k)
        vol = self.mass / rho
        grad = self.velocity_gradient(k)
        i, j, r, _ = self.pairs(x)
        w = np.exp(-(r * r).sum(axis=1) / self.h**2) - E9
        total = vol * (1.0 - E9)
        fit = v * total[:, None]
        np.add.at(fit, i, (v[j] + np.einsum("nab,nb->na", grad[j], r)) * (w * vol[j])[:, None])
        np.add.at(fit, j, (v[i] - np.einsum("nab,nb->na", grad[i], r)) * (w * vol[i])[:, None])
        np.add.at(total, i, w * vol[j])
        np.add.at(total, j, w * vol[i])
        return v - fit / total[:, None]
