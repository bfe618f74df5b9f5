"""Deliberately wrong operators and kernels: the conformance kit must fail each of them, naming
the property that broke (tests/test_conformance.py).

They live in an importable module because sphflow compiles the pair loop from a generated module
that imports the operator by its target, e.g. "broken_plugins:SIGN_FLIP" (pytest puts tests/ on
sys.path). Each is one plausible mistake away from a correct built-in.
"""
import math

import numpy as np
from numba import njit

from sphflow.plugin import Kernel, Options, ViscousOperator, Variable
from sphflow_std.kernels import gaussian


class EpsOptions(Options):
    eps: float = 0.01


def _mg_parameters(ctx, opts):
    return np.array([2.0 * (ctx.dim + 2) * ctx.mu, opts.eps * ctx.h * ctx.h])


# --- operators --------------------------------------------------------------------------------

@njit(cache=True)
def _sign_flip(r2, rdotu, u2, fr, d2wdr2, h, rho_i, rho_j, vol_j, prm):
    # MG with pi_ij = u_ji . r_ij (the OCR's dropped sign): anti-dissipative
    return -prm[0] * vol_j * rdotu / (r2 + prm[1]) * fr, 0.0


SIGN_FLIP = ViscousOperator(name="sign_flip", pair=_sign_flip, parameters=_mg_parameters, interior_limit=(1.0, 2.0),
                            conserves=frozenset({"linear_momentum", "angular_momentum"}), options=EpsOptions)


@njit(cache=True)
def _asymmetric(r2, rdotu, u2, fr, d2wdr2, h, rho_i, rho_j, vol_j, prm):
    # MG weighted by m_j / rho_i instead of V_j: right on a uniform density, not antisymmetric
    return prm[0] * vol_j * rho_j / rho_i * rdotu / (r2 + prm[1]) * fr, 0.0


ASYMMETRIC = ViscousOperator(name="asymmetric", pair=_asymmetric, parameters=_mg_parameters, interior_limit=(1.0, 2.0),
                             conserves=frozenset({"linear_momentum", "angular_momentum"}), options=EpsOptions)


@njit(cache=True)
def _morris(r2, rdotu, u2, fr, d2wdr2, h, rho_i, rho_j, vol_j, prm):
    return 0.0, prm[0] * vol_j * fr * r2 / (r2 + prm[1])


def _morris_parameters(ctx, opts):
    return np.array([2.0 * ctx.mu, opts.eps * ctx.h * ctx.h])


# Morris is correct, but claims angular momentum: its pair force is along u_ij, not r_ij
OVERCLAIMED = ViscousOperator(name="overclaimed", pair=_morris, parameters=_morris_parameters, interior_limit=(1.0, 0.0),
                              conserves=frozenset({"linear_momentum", "angular_momentum"}), options=EpsOptions)


def _k8_parameters(ctx, opts):
    return np.array([8.0 * ctx.mu, opts.eps * ctx.h * ctx.h])  # K = 2(n+2) written for 2D only


@njit(cache=True)
def _mg(r2, rdotu, u2, fr, d2wdr2, h, rho_i, rho_j, vol_j, prm):
    return prm[0] * vol_j * rdotu / (r2 + prm[1]) * fr, 0.0


WRONG_K_3D = ViscousOperator(name="wrong_k_3d", pair=_mg, parameters=_k8_parameters, interior_limit=(1.0, 2.0),
                             conserves=frozenset({"linear_momentum", "angular_momentum"}), options=EpsOptions)


@njit(cache=True, error_model="numpy")
def _nan_switch(r2, rdotu, u2, fr, d2wdr2, h, rho_i, rho_j, vol_j, prm):
    # an approaching-pairs switch written as the sign rdotu/|rdotu|: 0/0 for a pair moving together
    approaching = 0.5 * (1.0 - rdotu / abs(rdotu))
    return approaching * prm[0] * vol_j * rdotu / (r2 + prm[1]) * fr, 0.0


NAN_SWITCH = ViscousOperator(name="nan_switch", pair=_nan_switch, parameters=_mg_parameters, interior_limit=None,
                             conserves=frozenset({"linear_momentum", "angular_momentum"}), options=EpsOptions)


def _plain_python(r2, rdotu, u2, fr, d2wdr2, h, rho_i, rho_j, vol_j, prm):
    return prm[0] * vol_j * rdotu / (r2 + prm[1]) * fr, 0.0


NOT_JITTED = ViscousOperator(name="not_jitted", pair=_plain_python, parameters=_mg_parameters, interior_limit=(1.0, 2.0),
                             conserves=frozenset({"linear_momentum", "angular_momentum"}), options=EpsOptions)


# --- kernels ----------------------------------------------------------------------------------

SIGMA2 = gaussian.SIGMA[2]
E9 = gaussian.E9


@njit(cache=True)
def _w2(q, dim):
    # the 2D constant in every dimension
    return SIGMA2 * (math.exp(-q * q) - E9) if q < 3.0 else 0.0


@njit(cache=True)
def _dw2(q, dim):
    return -2.0 * q * SIGMA2 * math.exp(-q * q) if q < 3.0 else 0.0


@njit(cache=True)
def _d2w2(q, dim):
    return SIGMA2 * (4.0 * q * q - 2.0) * math.exp(-q * q) if q < 3.0 else 0.0


@njit(cache=True)
def _dwq2(q2, dim):
    return -2.0 * SIGMA2 * math.exp(-q2) if q2 < 9.0 else 0.0


WRONG_DIMENSION = Kernel(name="wrong_dimension", support=3.0, w=_w2, dw=_dw2, d2w=_d2w2, dwq=_dwq2,
                         default_h_over_dx=4.0 / 3.0)


@njit(cache=True)
def _dw_half(q, dim):
    # d/dq exp(-q^2) with the factor 2 forgotten
    return -q * gaussian.SIGMA[dim] * math.exp(-q * q) if q < 3.0 else 0.0


@njit(cache=True)
def _dwq_half(q2, dim):
    return -gaussian.SIGMA[dim] * math.exp(-q2) if q2 < 9.0 else 0.0


BAD_GRADIENT = Kernel(name="bad_gradient", support=3.0, w=gaussian.w, dw=_dw_half, d2w=gaussian.d2w, dwq=_dwq_half,
                      default_h_over_dx=4.0 / 3.0)

# the Gaussian (cut at 3h) declared with a 2.5h support
LEAKY_SUPPORT = Kernel(name="leaky_support", support=2.5, w=gaussian.w, dw=gaussian.dw, d2w=gaussian.d2w,
                       dwq=gaussian.dwq, default_h_over_dx=4.0 / 3.0)

# 1D w = a (1 - q^2)(4 - q^2)^2 on q < 2: normalised, smooth, zero with zero slope at q = 2,
# but negative for 1 < q < 2 while it declares positive=True
_POLY = np.polynomial.Polynomial([16.0, 0.0, -24.0, 0.0, 9.0, 0.0, -1.0])
A_1D = 1.0 / (2.0 * (_POLY.integ()(2.0) - _POLY.integ()(0.0)))


@njit(cache=True)
def _wn(q, dim):
    if q >= 2.0:
        return 0.0
    q2 = q * q
    return A_1D * (1.0 - q2) * (4.0 - q2) ** 2


@njit(cache=True)
def _dwn(q, dim):
    if q >= 2.0:
        return 0.0
    q2 = q * q
    return A_1D * q * (-48.0 + 36.0 * q2 - 6.0 * q2 * q2)


@njit(cache=True)
def _d2wn(q, dim):
    if q >= 2.0:
        return 0.0
    q2 = q * q
    return A_1D * (-48.0 + 108.0 * q2 - 30.0 * q2 * q2)


@njit(cache=True)
def _dwqn(q2, dim):
    if q2 >= 4.0:
        return 0.0
    return A_1D * (-48.0 + 36.0 * q2 - 6.0 * q2 * q2)


NEGATIVE_LOBE = Kernel(name="negative_lobe", support=2.0, w=_wn, dw=_dwn, d2w=_d2wn, dwq=_dwqn, default_h_over_dx=1.5,
                       dims=(1,), positive=True)


# --- integrators --------------------------------------------------------------------------------

from sphflow.plugin import Boundary  # noqa: E402
from sphflow_std.boundaries import dummy_wall  # noqa: E402
from sphflow_std.integrators.kdk_rkl2 import KdkRkl2  # noqa: E402
from sphflow_std.integrators.kick_drift_kick import KickDriftKick  # noqa: E402
from sphflow_std.integrators.rk4 import RK4  # noqa: E402


class EulerClaimingSecond(RK4):
    """Forward Euler declared second order."""

    name, stages, order = "euler_claiming_second", 1, 2

    def step(self, t, dt, x, v, rho, rhs):
        acc, drho = rhs(t, x, v, rho)
        x += dt * v
        v += dt * acc
        rho += dt * drho


class StageCopies(RK4):
    """RK4 that hands the right-hand side copies of its stage state instead of the arrays it was given."""

    name = "stage_copies"

    def step(self, t, dt, x, v, rho, rhs):
        super().step(t, dt, x, v, rho, lambda t, xs, vs, rs: rhs(t, xs.copy(), vs.copy(), rs.copy()))


class KdkForgetsPermute(KickDriftKick):
    """Kick-drift-kick whose slopes are not reordered with the particles."""

    name = "kdk_forgets_permute"

    def permute(self, order):
        pass


class KdkRestartsCold(KickDriftKick):
    """Kick-drift-kick that does not restore its 'slopes valid' flag on resume (recomputes them)."""

    name = "kdk_restarts_cold"

    def load_state(self, arrays):
        self.acc[:], self.drho[:] = arrays["acc"], arrays["drho"]


class KdkUnderstated(KickDriftKick):
    """Kick-drift-kick declaring two right-hand sides a step."""

    name, stages = "kdk_understated", 2


# --- wall handlers ------------------------------------------------------------------------------

@njit(cache=True)
def _wall_no_body_force(sum_w, sum_wp, sum_rho_g_r, prm):
    # Adami's extrapolation without its hydrostatic term: the Shepard mean of the fluid pressure
    return sum_wp / sum_w if sum_w > 0.0 else 0.0


@njit(cache=True)
def _wall_flipped(sum_w, sum_wp, sum_rho_g_r, prm):
    return (sum_wp - sum_rho_g_r) / sum_w if sum_w > 0.0 else 0.0


@njit(cache=True)
def _wall_zero(sum_w, sum_wp, sum_rho_g_r, prm):
    return 0.0


def _wall(name, fn):
    return Boundary(name=name, role="wall", options=dummy_wall.WallOptions, wall_pressure=fn,
                    wall_viscosity=dummy_wall.wall_viscosity, parameters=dummy_wall.parameters)


WALL_NO_BODY_FORCE = _wall("wall_no_body_force", _wall_no_body_force)
WALL_FLIPPED = _wall("wall_flipped", _wall_flipped)
WALL_ZERO = _wall("wall_zero", _wall_zero)


class _Crashing:
    """A diagnostic with a bug: it raises from its second frame on."""

    name = "crashing"
    options = Options

    def variables(self, dim, opts):
        return {"never": Variable("1", "recorded at t = 0 only")}

    def compute(self, frame, opts):
        if frame.t > 0.0:
            raise ZeroDivisionError("a bug in a diagnostic")
        return {"never": 0.0}


CRASHING_DIAGNOSTIC = _Crashing()


# --- whole distributions that break in other ways --------------------------------------------
# Module sources and entry_points.txt texts for the distributions tests/test_registry.py's
# distribution() writes (a plugin module cannot live here: importing it is the fault).

EXITING_MODULE = 'import sys\nsys.exit("this plugin exits on import")\n'  # SystemExit, not an Exception
CTRL_C_MODULE = "raise KeyboardInterrupt\n"  # a Ctrl-C while the plugin imports: not the plugin's fault
# a line before any [group] header, and a header without its closing bracket: importlib.metadata
# drops what they register without a word
MALFORMED_ENTRY_POINTS = ("lost = broken_plugins:SIGN_FLIP\n"
                          "[sphflow.viscous\n"
                          "also_lost = broken_plugins:ASYMMETRIC\n"
                          "[sphflow.kernels]\n"
                          "kept = broken_plugins:WRONG_DIMENSION\n")


class RklTwoStages(KdkRkl2):
    """Super time stepping held at 2 RKL2 stages whatever the step: unstable far beyond the
    viscous limit (the stiff-stability check must fail it)."""

    def stage_count(self, tau):
        return 2
