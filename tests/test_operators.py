"""Viscous operators inside a fully supported lattice and their conservation properties.

For a quadratic field the Taylor expansion is exact and the first-order part cancels on a
lattice symmetric about the particle, so the discrete operators equal lattice moments
contracted with the Hessian Q_a,kl = d2u_a/dx_k dx_l (PHYSICS.md 6, discrete sums):

    MG:     a_b = mu G_abkl Q_a,kl,  G_abkl = -(K/2) sum_j V_j r_a r_b r_k r_l W'(r) / (r (r^2 + eps h^2))
    Morris: a_b = mu M_kl Q_b,kl,    M_kl = -sum_j V_j r_k r_l W'(r) r / (r^2 + eps h^2)

computed here independently with numpy. The pair loop must equal them to round-off; the
moments themselves tend to the continuum ones (G = dd + dd + dd, M = d), which gives the
interior limits mu lap u + 2 mu grad div u (MG) and mu lap u (Morris) as h/dx grows.
"""
import numpy as np
import pytest

from sphflow.model import registry
from sphflow.loop.rhs import Physics, evaluate
from support import lattice

MU = 0.7


def quadratic_field(dim, seed=1):
    """u_a = 1/2 Q_a,kl x_k x_l + B_ak x_k with random symmetric Q_a and random B."""
    rng = np.random.default_rng(seed)
    Q = rng.normal(size=(dim, dim, dim))
    Q = 0.5 * (Q + Q.transpose(0, 2, 1))
    B = rng.normal(size=(dim, dim))
    return Q, B, lambda x: 0.5 * np.einsum("akl,nk,nl->na", Q, x, x) + x @ B.T


def setup(dim, h_over_dx, viscous, eps):
    dx = 0.1
    h = h_over_dx * dx
    support = registry.get("kernel", "gaussian").support * h
    n_side = 2 * int(np.ceil(support / dx)) + 3
    x = lattice(n_side, dx, dim)
    Q, B, u = quadratic_field(dim)
    rho, m = np.ones(len(x)), np.full(len(x), dx**dim)
    op = registry.get("viscous", viscous)
    r = evaluate(x, u(x), rho, m, Physics(dim=dim, h=h, rho0=1.0, c0=1.0, mu=MU), "gaussian", viscous,
                 op.options(eps=eps))
    centre = int(np.argmin((x**2).sum(axis=1)))
    rel = np.delete(x, centre, axis=0)  # r_j - r_i for every other particle
    rel = rel[(rel**2).sum(axis=1) < support**2]
    return r.acc_viscous[centre], Q, rel, h, dx


def moments(rel, h, dx, dim, eps):
    k = registry.get("kernel", "gaussian")
    r = np.sqrt((rel**2).sum(axis=1))
    dwdr = np.array([k.dw(s / h, dim) for s in r]) / h ** (dim + 1)
    vol = dx**dim
    base = vol * dwdr / (r * (r**2 + eps * h * h))
    G = -(2 * (dim + 2)) / 2 * np.einsum("n,na,nb,nk,nl->abkl", base, rel, rel, rel, rel)
    M = -np.einsum("n,nk,nl->kl", base * r * r, rel, rel)
    return G, M


def continuum_G(dim):
    d = np.eye(dim)
    return np.einsum("ab,kl->abkl", d, d) + np.einsum("ak,bl->abkl", d, d) + np.einsum("al,bk->abkl", d, d)


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("eps", [0.0, 0.01])
def test_pair_loop_equals_lattice_moments(dim, eps):
    for viscous in ("monaghan_gingold", "morris"):
        a, Q, rel, h, dx = setup(dim, 4 / 3, viscous, eps)
        G, M = moments(rel, h, dx, dim, eps)
        expected = MU * (np.einsum("abkl,akl->b", G, Q) if viscous == "monaghan_gingold"
                         else np.einsum("kl,bkl->b", M, Q))
        # ~100 terms of size |expected| each: round-off a few 1e-15 relative
        np.testing.assert_allclose(a, expected, rtol=1e-11, atol=1e-11 * np.abs(expected).max())


def test_interior_limits_approached_as_h_over_dx_grows():
    """Lattice moments -> continuum: monotone decrease of the error, below 1e-3 at h/dx = 3."""
    dim, eps = 2, 0.0
    errors = {"G": [], "M": []}
    for h_over_dx in (4 / 3, 2.0, 3.0):
        _, _, rel, h, dx = setup(dim, h_over_dx, "morris", eps)
        G, M = moments(rel, h, dx, dim, eps)
        errors["G"].append(np.abs(G - continuum_G(dim)).max() / 3.0)
        errors["M"].append(np.abs(M - np.eye(dim)).max())
    for name, errs in errors.items():
        assert errs[0] > errs[1] > errs[2], (name, errs)
        assert errs[2] < 1e-3, (name, errs)
    # at the paper's h/dx = 4/3: MG's lattice anisotropy (PHYSICS.md 5.4 finds ~6% on the
    # dissipation), Morris's sum nearly isotropic (smooth F = -W'/r, jump e^-9 at 3h)
    assert errors["G"][0] < 0.06 and errors["M"][0] < 2e-3


@pytest.mark.parametrize("viscous", ["monaghan_gingold", "morris"])
def test_declared_interior_limit_on_a_quadratic_field(viscous):
    """At h/dx = 3 the operator gives a mu lap u + b mu grad div u to the lattice error (<1e-3)."""
    dim = 2
    a, Q, _, _, _ = setup(dim, 3.0, viscous, eps=0.0)
    lap = np.einsum("akk->a", Q)
    grad_div = np.einsum("kkb->b", Q)
    ca, cb = registry.get("viscous", viscous).interior_limit
    expected = MU * (ca * lap + cb * grad_div)
    np.testing.assert_allclose(a, expected, atol=2e-3 * np.abs(expected).max())


def disordered_cloud(dim, n_side=9, seed=3):
    rng = np.random.default_rng(seed)
    dx = 0.1
    x = lattice(n_side, dx, dim) + rng.uniform(-0.3, 0.3, (n_side**dim, dim)) * dx
    v = rng.normal(size=x.shape)
    rho = rng.uniform(0.9, 1.1, len(x))
    m = rho * dx**dim * rng.uniform(0.8, 1.2, len(x))
    return x, v, rho, m, dx


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("viscous", ["monaghan_gingold", "morris", None])
def test_momentum_conservation_as_declared(dim, viscous):
    """Pair forces sum to zero (linear momentum) and, where declared, exert no net torque."""
    x, v, rho, m, dx = disordered_cloud(dim)
    r = evaluate(x, v, rho, m, Physics(dim=dim, h=4 / 3 * dx, rho0=1.0, c0=3.0, mu=MU), "gaussian", viscous)
    conserves = registry.get("viscous", viscous).conserves if viscous else {"linear_momentum", "angular_momentum"}
    for label, a in (("viscous", r.acc_viscous), ("total", r.acc)):
        if label == "viscous" and viscous is None:
            continue
        force = m[:, None] * a
        scale = np.abs(force).sum()
        assert np.abs(force.sum(axis=0)).max() < 1e-13 * scale, label
        torque = x[:, 0] * force[:, 1] - x[:, 1] * force[:, 0] if dim == 2 else np.cross(x, force)
        torque_scale = np.abs(torque).sum()
        net = np.abs(np.atleast_1d(torque.sum(axis=0))).max()
        if "angular_momentum" in conserves:
            assert net < 1e-13 * torque_scale, label
        else:  # Morris: the declaration is honest, its torque does not vanish
            assert net > 1e-6 * torque_scale, label


def test_coincident_and_isolated_particles_give_finite_zero_forces():
    x = np.array([[0.0, 0.0], [0.0, 0.0], [5.0, 5.0]])
    v = np.array([[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0]])
    for viscous in ("monaghan_gingold", "morris"):
        r = evaluate(x, v, np.ones(3), np.ones(3), Physics(dim=2, h=0.1, rho0=1.0, c0=1.0, mu=1.0), "gaussian", viscous)
        assert np.isfinite(r.acc).all() and (r.acc == 0).all() and (r.drho == 0).all()


def test_every_kernel_runs_in_the_loop_in_every_dimension():
    """Each registered kernel compiles into the pair loop in 1D, 2D and 3D (with MG; every
    operator runs through the loop in 2D and 3D in tests/test_conformance.py)."""
    for kernel in registry.names("kernel"):
        k = registry.get("kernel", kernel)
        for dim in k.dims:
            x, v, rho, m, dx = disordered_cloud(dim, n_side=5)
            r = evaluate(x, v, rho, m, Physics(dim=dim, h=k.default_h_over_dx * dx, rho0=1.0, c0=1.0, mu=1.0),
                         kernel, "monaghan_gingold")
            assert np.isfinite(r.acc).all() and r.npairs.sum() > 0
