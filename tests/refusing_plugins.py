"""Plugins that reach the refusals no built-in plugin reaches (tests/test_refusals.py registers
them through a distribution of its own): each differs from a built-in in the one way named."""
import dataclasses

from sphflow_std.integrators.kick_drift_kick import KickDriftKick
from sphflow_std.kernels.gaussian import KERNEL as GAUSSIAN
from sphflow_std.scenes.lid_driven_cavity import LidDrivenCavity
from sphflow_std.scenes.square_patch import SquarePatch

PLANAR_KERNEL = dataclasses.replace(GAUSSIAN, name="planar_gaussian", dims=(2,))  # no 3D normalisation


class _ThroughLid(LidDrivenCavity):
    """The cavity with its lid also moving down, into the fluid."""

    name = "through_lid"

    def build(self, opts, ctx):
        state = super().build(opts, ctx)
        state.walls["lid"].v[:, 1] = -0.1 * opts.U
        return state


class _LidWithoutNormal(LidDrivenCavity):
    """The cavity with a lid that gives no normal."""

    name = "lid_without_normal"

    def build(self, opts, ctx):
        state = super().build(opts, ctx)
        state.walls["lid"].normal = None
        return state


class _SpacingRaises(SquarePatch):
    name = "spacing_raises"

    def spacing(self, opts, resolution):
        raise ArithmeticError("no spacing for this square")


class _ZeroSpacing(SquarePatch):
    name = "zero_spacing"

    def spacing(self, opts, resolution):
        return 0.0


class _CountRaises(SquarePatch):
    name = "count_raises"

    def n_particles(self, opts, resolution):
        raise OverflowError("too many to count")


THROUGH_LID, LID_WITHOUT_NORMAL = _ThroughLid(), _LidWithoutNormal()
SPACING_RAISES, ZERO_SPACING, COUNT_RAISES = _SpacingRaises(), _ZeroSpacing(), _CountRaises()


class NoReset:
    """Kick-drift-kick, which carries its last slopes across steps, without the reset() that
    makes them follow a shift."""

    name = "kdk_no_reset"
    stages, order, viscous_number, options = (KickDriftKick.stages, KickDriftKick.order,
                                              KickDriftKick.viscous_number, KickDriftKick.options)
    __init__, step, state = KickDriftKick.__init__, KickDriftKick.step, KickDriftKick.state
    load_state, permute = KickDriftKick.load_state, KickDriftKick.permute

