"""The pair loop computes each pair's kernel factor once and writes it into both rows' entries.

It relies on the Verlet list being symmetric (j in row i exactly when i in row j) and on
``NeighbourList.back`` pairing every entry with its partner; where a partner is missing the row
computes its own factor. Either way the accelerations must be the ones of a loop that computes
every factor in its own row.
"""
import numpy as np
import pytest

from sphflow.neighbors import NeighbourList, _pair_partners
from sphflow.rhs import Physics, evaluate, loop_parameters


def _jittered(side, seed, period=()):
    rng = np.random.default_rng(seed)
    g = (np.arange(side) + 0.5) / side
    x = np.stack(np.meshgrid(g, g, indexing="ij"), axis=-1).reshape(-1, 2)
    return x + rng.uniform(-0.3, 0.3, x.shape) / side


@pytest.mark.parametrize("period", [(), (1.0, 1.0)])
def test_every_entry_has_its_partner(period):
    """back[kk] is the entry of row j holding i for the entry kk of row i holding j, both ways."""
    x = _jittered(24, 0)
    rhs = evaluate(x, np.zeros_like(x), np.ones(len(x)), np.full(len(x), 1 / 24**2),
                   Physics(dim=2, h=4 / 3 / 24, rho0=1.0, c0=1.0, mu=0.1), "gaussian", "monaghan_gingold")
    nb = NeighbourList(len(x), 2, 3 * 4 / 3 / 24, rhs.loop, period=period)
    nb.update(x)
    total = nb.offsets[-1]
    row = np.repeat(np.arange(len(x)), np.diff(nb.offsets))
    back = nb.back[:total]
    assert (back >= 0).all()
    assert (back[back] == np.arange(total)).all()
    assert (nb.nbr[back] == row).all() and (row[back] == nb.nbr[:total]).all()


def test_a_missing_partner_is_searched_for_and_marked():
    """An entry whose partner row lacks it gets -1, its partner pairing intact elsewhere."""
    offsets = np.array([0, 2, 3, 4], np.int64)  # row 0: 1, 2; row 1: 0; row 2: (not 0) 1
    nbr = np.array([1, 2, 0, 1], np.int32)
    back = np.zeros(4, np.int32)
    _pair_partners(offsets, nbr, back)
    assert back.tolist() == [2, -1, 0, -1]


def test_without_partners_every_row_computes_its_own_factors():
    """The factors with every partner missing (each row computes all of its own) give the same
    accelerations and density rates bit for bit as the ones shared between partner rows."""
    x = _jittered(30, 1)
    n = len(x)
    v = np.column_stack([x[:, 0] - 0.5, 0.5 - x[:, 1]])
    rho = 1.0 + 0.01 * np.random.default_rng(2).standard_normal(n)
    rhs = evaluate(x, v, rho, np.full(n, 1 / 30**2), Physics(dim=2, h=4 / 3 / 30, rho0=1.0, c0=10.0, mu=0.05),
                   "gaussian", "monaghan_gingold")
    shared_acc, shared_drho = rhs.acc.copy(), rhs.drho.copy()
    assert (rhs.neighbours.back[:rhs.neighbours.offsets[-1]] >= 0).all()
    rhs.neighbours.back[:] = -1
    rhs.neighbours.factor[:] = np.nan  # nothing left over from the shared evaluation
    args = rhs.loop_arguments(x, v, rho, np.full(n, 1 / 30**2))
    rhs.loop.rhs(*(args[name] for name in loop_parameters(rhs.loop)))
    assert np.array_equal(rhs.acc, shared_acc) and np.array_equal(rhs.drho, shared_drho)
    assert np.abs(shared_acc).max() > 0.0
