"""Plugins that reach the refusals no built-in plugin reaches (tests/test_refusals.py registers
them through a distribution of its own): each differs from a built-in in the one way named."""
import dataclasses

from sphflow_std.integrators.kick_drift_kick import KickDriftKick
from sphflow_std.kernels.gaussian import KERNEL as GAUSSIAN
from sphflow_std.scenes.hydrostatic_tank import HydrostaticTank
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


def _without_normal(scene: type, wall: str, name: str):
    """``scene`` whose wall set ``wall`` gives no normal, registered as ``name``."""

    def build(self, opts, ctx):
        state = scene.build(self, opts, ctx)
        state.walls[wall].normal = None
        return state

    return type(f"_{scene.__name__}Without{wall.title()}Normal", (scene,), {"name": name, "build": build})()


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


THROUGH_LID = _ThroughLid()
LID_WITHOUT_NORMAL = _without_normal(LidDrivenCavity, "lid", "lid_without_normal")  # a moving wall's
TANK_WITHOUT_NORMALS = _without_normal(HydrostaticTank, "wall", "tank_without_normals")  # fixed walls'

SPACING_RAISES, ZERO_SPACING, COUNT_RAISES = _SpacingRaises(), _ZeroSpacing(), _CountRaises()


class NoReset:
    """Kick-drift-kick, which carries its last slopes across steps, without the reset() that
    makes them follow a shift."""

    name = "kdk_no_reset"
    stages, order, viscous_number, options = (KickDriftKick.stages, KickDriftKick.order,
                                              KickDriftKick.viscous_number, KickDriftKick.options)
    __init__, step, state = KickDriftKick.__init__, KickDriftKick.step, KickDriftKick.state
    load_state, permute = KickDriftKick.load_state, KickDriftKick.permute

