"""Broken and clashing plugins: real distributions (a dist-info folder with an entry_points.txt)
are written to a temporary folder on the path; sphflow must warn, list them, keep working for
what does not use them, and refuse with one message what names them."""
import dataclasses
import json
import os
import re
import subprocess
from pathlib import Path

import pytest
import xarray as xr

import broken_plugins
from sphflow.model import registry
from sphflow.plugin import Options
from sphflow.testing.distribution import distribution
from sphflow_std.integrators.rk4 import RK4
from support import SPHFLOW

TESTS = Path(__file__).parent
CASE = "cases/stretch.yaml"
QUICK = ["--set", "discretization.resolution=20", "--set", "time.t_end=0.02", "--set", "output.every=0.01"]

# one line per module: an import that raises, and a scene without its build method
RAISING = 'raise RuntimeError("this plugin refuses to load")\n'
HALF_SCENE = '''
from sphflow.plugin import Options

class HalfScene:
    name, options = "half", Options

    def dim(self, opts): return 2

    def spacing(self, opts, resolution): return 1.0 / resolution

    def n_particles(self, opts, resolution): return resolution ** 2

    def reference(self, opts, ctx): return {}

SCENE = HalfScene()
'''


@pytest.fixture
def on_path(monkeypatch):
    """Put folders on sys.path (and on PYTHONPATH for the CLI), with the registry's caches cleared
    before and after."""
    def add(*folders: Path) -> dict:
        for folder in folders:
            monkeypatch.syspath_prepend(str(folder))
        registry.refresh()
        return {**os.environ, "PYTHONPATH": os.pathsep.join(map(str, (*folders, TESTS)))}

    yield add
    monkeypatch.undo()
    registry.refresh()


@pytest.fixture
def broken(tmp_path, on_path):
    """sphflow-broken 0.3: four broken plugins, one of each kind of fault, and one good one."""
    root = tmp_path / "broken"
    distribution(root, "sphflow-broken", "0.3", {
        "sphflow.kernels": ["missing = sphflow_no_such_module:KERNEL",      # the import fails
                            "miscast = broken_plugins:SIGN_FLIP"],          # a viscous operator as a kernel
        "sphflow.viscous": ["raising = raising_plugin:OPERATOR",            # the module raises
                            "fine = broken_plugins:SIGN_FLIP"],
        "sphflow.scenes": ["half = half_scene:SCENE"],                      # no build method
    })
    (root / "raising_plugin.py").write_text(RAISING)
    (root / "half_scene.py").write_text(HALF_SCENE)
    return on_path(root)


@pytest.fixture
def clash(tmp_path, on_path):
    """Two distributions register the viscous operator 'twin', with different targets."""
    a = distribution(tmp_path / "a", "sphflow-twin-a", "1.0", {"sphflow.viscous": ["twin = broken_plugins:SIGN_FLIP"]})
    b = distribution(tmp_path / "b", "sphflow-twin-b", "2.0", {"sphflow.viscous": ["twin = broken_plugins:ASYMMETRIC"]})
    return on_path(a, b)


def sphflow(*args, env: dict, timeout=300):
    """The installed CLI in a fresh process that sees the distributions of ``env``."""
    return subprocess.run([str(SPHFLOW), *map(str, args)], capture_output=True, text=True, env=env, timeout=timeout)


def one_message(res) -> str:
    """The stderr of a bad-input exit: status 2, one error line (wrapped), no traceback."""
    assert res.returncode == 2, (res.returncode, res.stdout, res.stderr)
    assert "Traceback" not in res.stdout + res.stderr
    assert res.stderr.count("error:") == 1 and "Warning" not in res.stderr, res.stderr
    return " ".join(res.stderr.split())


def listed(res) -> tuple[dict[str, list[str]], list[str]]:
    """`sphflow plugins` read back: {name: [its rows' status]}, and the reason lines after the table."""
    assert res.returncode == 0 and "Traceback" not in res.stderr, res.stderr
    status, reasons = {}, []
    for line in res.stdout.splitlines():
        cells = re.split(r"\s{2,}", line.strip())  # printed wide: no cell wraps
        if len(cells) == 4 and cells[1] in ("ok", "broken", "clash"):  # a row of a group's table
            status.setdefault(cells[0], []).append(cells[1])
        elif line.startswith("sphflow.") and "'" in line:  # a reason (a group's title has no quote)
            reasons.append(line)
    return status, reasons


# --- the contract of each group -------------------------------------------------------------

def test_every_installed_plugin_meets_its_contract():
    plugins = registry.all_plugins()
    assert {p.kind for p in plugins} >= set(registry.CONTRACTS)
    assert [p for p in plugins if p.status != "ok"] == []


class NoStep(RK4):
    """Everything an integrator has but its step."""

    name = "no_step"
    step = None


class UncallableCompute:
    name, options = "uncallable", Options
    compute = 3.0

    def variables(self, dim, opts):
        return {}


@pytest.mark.parametrize("kind,obj,words", [
    ("kernel", broken_plugins.SIGN_FLIP, ["ViscousOperator", "not a sphflow.plugin.Kernel"]),
    ("viscous", dataclasses.replace(broken_plugins.SIGN_FLIP, pair=None), ["pair", "not callable"]),
    ("integrator", RK4(4, 2), ["RK4 instance", "not a class"]),
    ("integrator", NoStep, ["step", "not callable", "Integrator"]),
    ("diagnostic", UncallableCompute(), ["compute", "not callable", "Diagnostic"]),
])
def test_an_object_that_breaks_its_contract_is_named_with_what_it_lacks(kind, obj, words):
    problem = registry.contract_problem(kind, obj)
    for w in words:
        assert w in problem, problem


# --- a broken distribution ------------------------------------------------------------------

def test_broken_plugins_are_left_out_of_the_names_with_one_warning_each(broken):
    with pytest.warns(registry.PluginWarning) as caught:
        kernels, viscous, scenes = registry.names("kernel"), registry.names("viscous"), registry.names("scene")
        registry.names("kernel")  # a second listing warns no more
    assert "gaussian" in kernels and not {"missing", "miscast"} & set(kernels)
    assert "fine" in viscous and "raising" not in viscous and "half" not in scenes
    messages = sorted(str(w.message) for w in caught)
    assert len(messages) == 4, messages
    for plugin, group, error in [("missing", "sphflow.kernels", "ModuleNotFoundError: No module named "
                                                                "'sphflow_no_such_module'"),
                                 ("miscast", "sphflow.kernels", "not a sphflow.plugin.Kernel"),
                                 ("raising", "sphflow.viscous", "RuntimeError: this plugin refuses to load"),
                                 ("half", "sphflow.scenes", "has no build")]:
        [m] = [m for m in messages if f"'{plugin}'" in m]
        assert group in m and "sphflow-broken 0.3" in m and error in m, m


def test_naming_a_broken_plugin_raises_the_bad_input_error_with_its_reason(broken):
    with pytest.raises(registry.BrokenPlugin) as exc:
        registry.get("viscous", "raising")
    assert isinstance(exc.value, registry.UnknownPlugin)  # what callers turn into bad input
    assert "'raising'" in str(exc.value) and "sphflow-broken 0.3" in str(exc.value) and "refuses" in str(exc.value)
    assert registry.info("viscous", "raising").status.startswith("broken: loading it raised RuntimeError")
    assert registry.get("viscous", "fine") is broken_plugins.SIGN_FLIP  # its good neighbour loads


def test_plugins_lists_the_broken_ones_with_their_reason(broken):
    status, reasons = listed(sphflow("plugins", env={**broken, "COLUMNS": "200"}))
    assert {name: status[name] for name in ("missing", "miscast", "raising", "half")} == {
        "missing": ["broken"], "miscast": ["broken"], "raising": ["broken"], "half": ["broken"]}
    for name in ("fine", "gaussian", "monaghan_gingold", "square_patch"):
        assert status[name] == ["ok"]
    assert reasons == [
        "sphflow.kernels 'miscast' (sphflow-broken 0.3, broken_plugins:SIGN_FLIP): broken: the object is a "
        "ViscousOperator, not a sphflow.plugin.Kernel",
        "sphflow.kernels 'missing' (sphflow-broken 0.3, sphflow_no_such_module:KERNEL): broken: loading it raised "
        "ModuleNotFoundError: No module named 'sphflow_no_such_module'",
        "sphflow.viscous 'raising' (sphflow-broken 0.3, raising_plugin:OPERATOR): broken: loading it raised "
        "RuntimeError: this plugin refuses to load",
        "sphflow.scenes 'half' (sphflow-broken 0.3, half_scene:SCENE): broken: the HalfScene has no build (Scene)",
    ]


def test_schema_still_works_without_the_broken_ones(broken):
    res = sphflow("schema", env=broken)
    assert res.returncode == 0, res.stderr
    kernels = json.loads(res.stdout)["$defs"]["Discretization"]["properties"]["kernel"]["anyOf"][0]["enum"]
    assert "gaussian" in kernels and "missing" not in kernels
    assert "PluginWarning" in res.stderr and "'missing'" in res.stderr


def test_a_run_that_does_not_name_a_broken_plugin_runs(broken, tmp_path):
    res = sphflow("run", CASE, *QUICK, "--out", tmp_path / "out", env=broken)
    assert res.returncode == 0, res.stderr
    assert (tmp_path / "out" / "stretch.nc").exists()


def test_a_case_naming_a_broken_plugin_gets_one_error(broken, tmp_path):
    msg = one_message(sphflow("run", CASE, *QUICK, "--set", "discretization.kernel=missing",
                              "--out", tmp_path / "out", env=broken))
    assert "discretization.kernel" in msg and "kernel 'missing'" in msg and "sphflow-broken 0.3" in msg
    assert "No module named 'sphflow_no_such_module'" in msg
    assert not (tmp_path / "out").exists()


def test_a_plugin_that_raises_mid_run_ends_the_run_failed_with_its_frames_and_exit_1(tmp_path, on_path):
    """A bug in a plugin is not a user's mistake: the dataset is finished with status "failed"
    and the frames before, one line names the exception, exit 1; the traceback only with
    SPHFLOW_TRACEBACK=1. The diagnostic here raises from its second frame on."""
    env = on_path(distribution(tmp_path / "crash", "sphflow-crash", "0.1",
                               {"sphflow.diagnostics": ["crashing = broken_plugins:CRASHING_DIAGNOSTIC"]}))
    args = ("run", CASE, *QUICK, "--set", "output.diagnostics=[energy, crashing]", "--out", tmp_path / "out")
    res = sphflow(*args, env=env)
    assert res.returncode == 1 and "Traceback" not in res.stderr, res.stderr
    assert len(res.stderr.strip().splitlines()) == 1 and "ZeroDivisionError: a bug in a diagnostic" in res.stderr
    with xr.open_dataset(tmp_path / "out" / "stretch.nc") as ds:
        assert ds.attrs["status"] == "failed" and ds.sizes["time"] == 1 and float(ds.time[0]) == 0.0
    shown = sphflow(*args, "--overwrite", env={**env, "SPHFLOW_TRACEBACK": "1"})  # the failed run is resumable
    assert shown.returncode == 1 and "Traceback" in shown.stderr


# --- two distributions, one name ------------------------------------------------------------

def test_a_clash_is_an_error_naming_both_distributions_and_targets(clash):
    with pytest.raises(registry.PluginClash) as exc:
        registry.get("viscous", "twin")
    msg = str(exc.value)
    assert "sphflow-twin-a 1.0, broken_plugins:SIGN_FLIP" in msg and "sphflow-twin-b 2.0, broken_plugins:ASYMMETRIC" in msg
    assert "twin" not in registry.names("viscous")  # not one of them picked silently


def test_plugins_shows_the_clash_and_a_case_naming_it_gets_one_error(clash, tmp_path):
    status, reasons = listed(sphflow("plugins", env={**clash, "COLUMNS": "200"}))
    assert status["twin"] == ["clash", "clash"]
    assert reasons == [
        "sphflow.viscous 'twin' (sphflow-twin-a 1.0, broken_plugins:SIGN_FLIP): clash with sphflow-twin-b 2.0, "
        "broken_plugins:ASYMMETRIC",
        "sphflow.viscous 'twin' (sphflow-twin-b 2.0, broken_plugins:ASYMMETRIC): clash with sphflow-twin-a 1.0, "
        "broken_plugins:SIGN_FLIP",
    ]
    msg = one_message(sphflow("validate", CASE, "--set", "physics.viscous=twin", env=clash))
    assert "physics.viscous" in msg and "sphflow-twin-a 1.0" in msg and "sphflow-twin-b 2.0" in msg


def test_the_same_distribution_seen_twice_is_no_clash(tmp_path, on_path):
    # importlib.metadata hides the copy later on the path; the line written twice reaches the registry twice
    line = "again = broken_plugins:SIGN_FLIP"
    first = distribution(tmp_path / "site", "sphflow-again", "1.0", {"sphflow.viscous": [line, line]})
    leftover = distribution(tmp_path / "leftover", "sphflow-again", "1.0", {"sphflow.viscous": [line]})
    on_path(first, leftover)
    assert registry.get("viscous", "again") is broken_plugins.SIGN_FLIP
    assert [p.status for p in registry.all_plugins() if p.name == "again"] == ["ok"]
