"""The command-line contract: bad input is one clear message and exit 2, never a traceback."""
import pytest

from support import sphflow

CASE = "cases/stretch.yaml"


def bad(*args):
    res = sphflow(*args)
    assert res.returncode == 2, (res.returncode, res.stdout, res.stderr)
    assert "Traceback" not in res.stderr + res.stdout
    return " ".join(res.stderr.split())


def test_unknown_key_names_it_and_suggests(tmp_path):
    msg = bad("run", CASE, "--set", "fluid.nuu=0.1", "--out", tmp_path)
    assert "fluid.nuu" in msg and "did you mean 'nu'" in msg and CASE in msg
    assert not list(tmp_path.iterdir())


def test_unknown_plugin_lists_the_installed_ones(tmp_path):
    msg = bad("run", CASE, "--set", "physics.viscous=moris", "--out", tmp_path)
    assert "physics.viscous" in msg and "did you mean 'morris'" in msg and "monaghan_gingold" in msg


@pytest.mark.parametrize("setting,words", [
    ("fluid.nu=-1", ["fluid.nu", "greater than or equal to 0"]),
    ("time.t_end=0", ["time.t_end", "greater than 0"]),
    ("discretization.h_over_dx=0.5", ["h_over_dx", "too small"]),
    ("discretization.resolution=many", ["discretization.resolution", "integer"]),
    ("physics.viscous.eps=-", ["physics.viscous.eps"]),
])
def test_out_of_range_values(tmp_path, setting, words):
    msg = bad("validate", CASE, "--set", setting)
    for w in words:
        assert w in msg


def test_malformed_yaml_gives_line_and_column(tmp_path):
    f = tmp_path / "broken.yaml"
    f.write_text("name: x\nscene: {name: square_patch\nfluid: 1\n")
    msg = bad("run", f)
    assert "broken.yaml:" in msg and "malformed YAML" in msg


def test_missing_file_and_bad_override_syntax():
    assert "no such file" in bad("run", "nope.yaml")
    assert "KEY=VALUE" in bad("run", CASE, "--set", "fluid.nu")


def test_validate_prints_the_composed_model():
    res = sphflow("validate", CASE)
    assert res.returncode == 0, res.stderr
    out = res.stdout
    for words in ("monaghan_gingold", "6400 in 2D", "binds", "left out", "body force", "memory"):
        assert words in out


def test_validate_shows_a_super_stepped_viscous_term():
    """kdk_rkl2 leaves the viscous limit out of dt: validate says what it super-steps instead."""
    res = sphflow("validate", CASE, "--set", "time.integrator=kdk_rkl2", "--set", "discretization.resolution=160")
    assert res.returncode == 0, res.stderr
    assert "dt limit: viscous" not in res.stdout
    assert "super-stepped (kdk_rkl2)" in res.stdout and "forward-Euler" in res.stdout


def test_plugins_lists_every_group_with_its_distribution():
    res = sphflow("plugins")
    assert res.returncode == 0
    for words in ("sphflow.kernels", "gaussian", "sphflow.viscous", "morris", "sphflow.scenes", "square_patch",
                  "sphflow.diagnostics", "sphflow.integrators", "sphflow 0.1.0"):
        assert words in res.stdout
