"""discretization.pair_evaluation: symmetric (issue 21): each pair of fluid particles evaluated once
for both, scattered race-free by cell colours, against the gather that evaluates it from each side.

Every single contribution is bit for bit the gather's (r_ji = -r_ij and u_ji = -u_ij exactly); only
the order in which each row sums them differs. Each order of a sum of n terms x_k rounds it by at
most (n - 1) u sum|x_k| (u = 2^-53, half an ulp of 1: Higham, Accuracy and Stability of Numerical
Algorithms, 4.2), so two orders differ by at most (n - 1) ulps of sum|x_k|; the tolerance is 2 (n -
1) ulps of the field's largest magnitude, n the largest pair count of a row (44 here): that takes
sum|x_k| <= 2 max|field|, a row's terms not cancelling much (at rest they would: the states are
disturbed). Measured 2026-12-21 (the states below), the largest difference in ulps of max |acc|,
|acc_viscous|, |drho|: stretch 2.5 / 2.0 / 5.0, cavity 2.8 / 1.0 / 5.5, taylor_green 4.0 / 4.0 /
7.0, dam break 6.0 / 1.5 / 3.5; the bound is 86 ulps. The pair counts and the budget's wall parts (a
wall pair is row i's alone, summed in the gather's order) are equal exactly.
"""
import json
import os
import subprocess
import sys

import numpy as np
import pytest

from sphflow.case.load import load_case
from sphflow.case.overrides import parse_overrides
from sphflow.model.compose import compose
from sphflow.run.simulation import Simulation
from support import run_dataset

SMALL = ["discretization.resolution=20", "output.diagnostics=[energy]"]
CASES = {  # a free surface; walls with no slip; a periodic box; walls, gravity and delta-SPH diffusion
    "stretch": ("cases/stretch.yaml", SMALL),
    "cavity": ("cases/cavity.yaml", SMALL),
    "taylor_green": ("cases/taylor_green.yaml", SMALL),
    "dam_break": ("cases/dam_break.yaml", SMALL),
}
FIELDS = ("acc", "acc_viscous", "drho")


def one_rhs(name: str, pair_evaluation: str) -> dict[str, np.ndarray]:
    """One right-hand side of a case at a disturbed state (random velocities, densities 1% off,
    the same for both loops: at rest most terms vanish), its rates, pair counts and wall parts."""
    case, sets = CASES[name]
    sim = Simulation(compose(load_case(case, parse_overrides(sets + [f"discretization.pair_evaluation={pair_evaluation}"]))))
    P, r = sim.particles, sim.rhs_fn
    fl = P.fluid
    rng = np.random.default_rng(21)
    P.v[fl] += rng.normal(0.0, 0.1, P.v[fl].shape)
    P.rho[fl] *= rng.uniform(0.99, 1.01, P.rho[fl].shape)
    sim.rhs(0.0, P.x, P.v, P.rho)
    out = {f: getattr(r, f).copy() for f in FIELDS}
    out["npairs"] = r.npairs[:r.n_fluid].copy()
    if r.split is not None:
        out["split_walls"] = r.split.all[:r.n_fluid, :-1].copy()  # the last column is diffusion's (a sum of fluid pairs)
    return out


def ulps(a: np.ndarray, b: np.ndarray) -> float:
    """The largest |a - b| in ulps of max |a|."""
    return float(np.abs(a - b).max() / np.spacing(np.abs(a).max()))


@pytest.mark.parametrize("name", CASES)
def test_symmetric_gives_the_gathers_rates_to_the_rounding_of_a_reordered_sum(name):
    gather, symmetric = one_rhs(name, "gather"), one_rhs(name, "symmetric")
    assert np.array_equal(gather["npairs"], symmetric["npairs"])
    bound = 2 * (gather["npairs"].max() - 1)
    for field in FIELDS:
        assert np.abs(gather[field]).max() > 0.0
        assert ulps(gather[field], symmetric[field]) <= bound, (field, ulps(gather[field], symmetric[field]), bound)
    if "split_walls" in gather:
        assert np.abs(gather["split_walls"]).max() > 0.0
        assert np.array_equal(gather["split_walls"], symmetric["split_walls"])


_TWO_THREADS = """
import json, sys
import numba
sys.path.insert(0, "tests")
from test_symmetric_pairs import CASES, one_rhs
got = {name: {k: v.tolist() for k, v in one_rhs(name, "symmetric").items()} for name in CASES}
print(json.dumps({"threads": numba.get_num_threads(), "rows": got}))
"""


def test_symmetric_is_bit_identical_on_one_and_two_threads():
    """The colours fix every row's order of summation, whatever thread takes which cell; two threads
    in a fresh process (this one runs with NUMBA_NUM_THREADS=1)."""
    env = {**os.environ, "NUMBA_NUM_THREADS": "2"}
    done = subprocess.run([sys.executable, "-c", _TWO_THREADS], capture_output=True, text=True, env=env, timeout=600)
    assert done.returncode == 0, done.stderr
    two = json.loads(done.stdout.strip().splitlines()[-1])
    assert two["threads"] == 2
    for name in CASES:
        one = one_rhs(name, "symmetric")
        for key, value in one.items():
            assert np.array_equal(value, np.array(two["rows"][name][key])), (name, key)


def test_symmetric_stretch_keeps_the_gathers_kinetic_energy_to_t_A0_1(tmp_path):
    """Physics check against the gather (this tree's default loop, not an independent solution): the
    stretching square at L/dx 40 to t A0 = 1, E_k(1)/E_k0 of the symmetric run equals the gather's
    to 1e-10 relative: the reordered sums' rounding (1e-16 per rhs) does not grow into the energy
    history. Measured 2026-12-21 (2,503 right-hand sides each): 0.1355179535855831 (gather),
    0.13551795358558308 (symmetric), relative difference -2.2e-16."""
    ratios = {}
    for mode in ("gather", "symmetric"):
        sets = ("discretization.resolution=40", "output.every=0.5", "output.diagnostics=[energy]",
                f"discretization.pair_evaluation={mode}")
        with run_dataset(tmp_path / mode, "cases/stretch.yaml", *sets) as ds:
            assert ds.attrs["status"] == "completed"
            ratios[mode] = float(ds.kinetic_energy[-1] / ds.kinetic_energy[0])
    assert ratios["gather"] < 0.5  # the run did decay its energy
    assert abs(ratios["symmetric"] / ratios["gather"] - 1.0) < 1e-10, ratios
