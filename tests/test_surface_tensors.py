"""Section-IV tensors near a flat free surface against the limits and tables of PHYSICS.md 6."""
import math

import numpy as np
import pytest
from scipy.integrate import quad

from sphflow.model import registry
from sphflow.analysis.surface import COMPONENTS, plot_surface_tensors, surface_tensors

pytestmark = pytest.mark.filterwarnings("error::scipy.integrate.IntegrationWarning")

CASES = [(kernel, dim) for kernel in ("gaussian", "wendland_c2") for dim in (2, 3)]
INTERIOR = {"hF_nnn": 0, "hF_ntt": 0, "hN_n": 0, "G_nnnn": 3, "G_nntt": 1, "G_tttt": 3, "M_nn": 1, "M_tt": 1}


def _at(ds, name, x):
    return float(ds[name].sel(d_over_h=x))


def _kernel_moment(kernel, dim):
    """I = int w dq (2D) or J = int q w dq (3D), from w itself rather than from w'."""
    k = registry.get("kernel", kernel)
    return quad(lambda q: k.w.py_func(q, dim) * q ** (dim - 2), 0, k.support, epsrel=1e-13)[0]


@pytest.fixture(scope="module")
def profiles():
    """Each case once, at d = 0, inside the support and deep in the fluid."""
    def make(kernel, dim):
        support = registry.get("kernel", kernel).support
        return surface_tensors(kernel, dim, sorted({0.0, 0.375, 0.5, 1.0, 1.5, 2.0, support, support + 1}))
    return {case: make(*case) for case in CASES}


@pytest.mark.parametrize("case", CASES)
def test_full_support_values_in_the_interior(profiles, case):
    ds = profiles[case]
    support = registry.get("kernel", case[0]).support
    for x in ds.d_over_h.values[ds.d_over_h.values >= support]:
        for name, value in INTERIOR.items():
            assert _at(ds, name, x) == pytest.approx(value, rel=1e-6, abs=1e-9), (name, x)


@pytest.mark.parametrize("case", CASES)
def test_second_order_tensors_are_halved_at_the_surface(profiles, case):
    for name in ("G_nnnn", "G_nntt", "G_tttt", "M_nn", "M_tt"):
        assert _at(profiles[case], name, 0.0) == pytest.approx(INTERIOR[name] / 2, rel=1e-6)


@pytest.mark.parametrize("case", CASES)
def test_first_order_closed_forms_at_the_surface(profiles, case):
    kernel, dim = case
    K, m = 2 * (dim + 2), _kernel_moment(kernel, dim)
    expected = (
        {"hF_nnn": -4 * K / 3 * m, "hF_ntt": -2 * K / 3 * m, "hN_n": -4 * m}
        if dim == 2
        else {"hF_nnn": -K * math.pi * m, "hF_ntt": -K * math.pi / 2 * m, "hN_n": -4 * math.pi * m}
    )
    for name, value in expected.items():
        assert _at(profiles[case], name, 0.0) == pytest.approx(value, rel=1e-6), name


@pytest.mark.parametrize(
    "case, name, value, abs_",
    [
        (("gaussian", 2), "hN_n", -1.12928, 5e-6),
        (("gaussian", 2), "hF_nnn", -3.01140, 5e-6),
        (("gaussian", 2), "hF_ntt", -1.50570, 5e-6),
        (("wendland_c2", 2), "hN_n", -14 / (3 * math.pi), 1e-9),
        (("wendland_c2", 2), "hF_nnn", -3.96119, 5e-6),
        (("gaussian", 3), "hN_n", -1.13032, 5e-6),
        (("wendland_c2", 3), "hN_n", -1.5, 1e-9),
    ],
)
def test_kernel_constants_table(profiles, case, name, value, abs_):
    assert _at(profiles[case], name, 0.0) == pytest.approx(value, abs=abs_)


def test_kernel_moments_table():
    assert _kernel_moment("gaussian", 2) == pytest.approx(0.282319, abs=5e-7)
    assert _kernel_moment("wendland_c2", 2) == pytest.approx(7 / (6 * math.pi), rel=1e-12)
    assert _kernel_moment("gaussian", 3) == pytest.approx(0.089948, abs=5e-7)
    assert _kernel_moment("wendland_c2", 3) == pytest.approx(3 / (8 * math.pi), rel=1e-12)


def test_mg_normal_coefficient_3d(profiles):
    for case, value in ((("gaussian", 3), -1.41290), (("wendland_c2", 3), -1.875)):
        ds = profiles[case]
        assert _at(ds, "hF_nnn", 0.0) - _at(ds, "hF_ntt", 0.0) == pytest.approx(value, abs=5e-6)


# Gaussian 2D profile table of PHYSICS.md 6, columns hF_yyy hF_yxx hN_y G_yyyy G_xxyy M_yy M_xx.
# hN_y(1.0) is -0.415149, printed there as -0.4152 (rounded twice); the correct rounding is used.
PROFILE = {
    0.5: (-2.6115, -0.9060, -0.8794, 1.572, 0.591, 0.541, 0.760),
    1.0: (-1.3754, -0.2852, -0.4151, 2.042, 0.815, 0.714, 0.922),
    1.5: (-0.4198, -0.0547, -0.1186, 2.625, 0.953, 0.894, 0.983),
    2.0: (-0.0748, -0.0064, -0.0203, 2.917, 0.993, 0.978, 0.998),
}
PROFILE_COLUMNS = ("hF_nnn", "hF_ntt", "hN_n", "G_nnnn", "G_nntt", "M_nn", "M_tt")


@pytest.mark.parametrize("x", sorted(PROFILE))
def test_gaussian_2d_profile_table(profiles, x):
    for name, value in zip(PROFILE_COLUMNS, PROFILE[x]):
        half_unit = 5e-5 if name[0] == "h" else 5e-4
        assert _at(profiles["gaussian", 2], name, x) == pytest.approx(value, abs=half_unit), name


def test_stretching_square_top_row(profiles):
    """PHYSICS.md 6: continuous h<div V>_y/(mu A0) at d = 0.375h, MG 1.709 and Morris 0.981."""
    ds = profiles["gaussian", 2]
    assert _at(ds, "hF_ntt", 0.375) - _at(ds, "hF_nnn", 0.375) == pytest.approx(1.709, abs=5e-4)
    assert -_at(ds, "hN_n", 0.375) == pytest.approx(0.981, abs=5e-4)


@pytest.mark.parametrize("case", CASES + [("cubic_spline", 2)])
def test_quadrature_is_converged(case):
    x = np.linspace(0.0, 3.2, 17)
    default, tight = surface_tensors(*case, x), surface_tensors(*case, x, epsrel=1e-13)
    for name in COMPONENTS:
        np.testing.assert_allclose(default[name], tight[name], rtol=1e-6, atol=1e-12, err_msg=name)


def test_dataset_layout_and_plot(tmp_path):
    ds = surface_tensors("wendland_c2", 3, np.linspace(0, 2, 5))
    assert set(ds.data_vars) == set(COMPONENTS)
    assert ds.attrs["kernel"] == "wendland_c2" and ds.attrs["dim"] == 3 and ds.attrs["K"] == 10
    assert all(ds[name].attrs["long_name"] for name in COMPONENTS)
    plot_surface_tensors(ds, tmp_path / "surface.png")
    assert (tmp_path / "surface.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
