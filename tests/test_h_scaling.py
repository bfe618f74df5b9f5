"""discretization.h_scaling: h proportional to dx^exponent, anchored at a reference resolution."""
import pytest

from sphflow.model.compose import compose
from sphflow.errors import CaseError
from sphflow.case.load import load_case
from sphflow.case.overrides import parse_overrides

STRETCH = "cases/stretch.yaml"


def _model(*overrides):
    return compose(load_case(STRETCH, parse_overrides(["time.t_end=0.05", "output.every=0.05", *overrides])))


def test_square_root_scaling_doubles_h_over_dx_at_four_times_the_resolution():
    model = _model("discretization.resolution=80", "discretization.h_over_dx=1.5",
                   "discretization.h_scaling={exponent: 0.5, reference_resolution: 20}")
    assert model.h / model.dx == pytest.approx(3.0, rel=1e-14)


def test_at_the_reference_resolution_and_with_exponent_one_h_is_unchanged():
    fixed = _model("discretization.resolution=40")
    at_reference = _model("discretization.resolution=40",
                          "discretization.h_scaling={exponent: 0.5, reference_resolution: 40}")
    linear = _model("discretization.resolution=40",
                    "discretization.h_scaling={exponent: 1, reference_resolution: 10}")
    assert at_reference.h == fixed.h and linear.h == fixed.h


@pytest.mark.parametrize("value", ["{exponent: 0, reference_resolution: 20}", "{exponent: 1.5, reference_resolution: 20}",
                                   "{exponent: 0.5}", "{exponent: 0.5, reference_resolution: 20, base: 3}"])
def test_bad_scaling_is_refused_at_its_key(value):
    with pytest.raises(CaseError, match="h_scaling"):
        _model("discretization.resolution=40", f"discretization.h_scaling={value}")


def test_a_scaling_that_shrinks_h_below_the_kernel_is_refused_at_its_key():
    with pytest.raises(CaseError, match="discretization.h_scaling.*scaled to"):
        _model("discretization.resolution=10", "discretization.h_over_dx=0.7",
               "discretization.h_scaling={exponent: 0.5, reference_resolution: 40}")
