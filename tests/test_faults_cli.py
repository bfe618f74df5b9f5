"""Faults a hostile new user found in the commands around a run (issue 20, part 4): outputs
that cannot be written (`analyze surface`, `analyze profile`, `export`), a netCDF that is not
a sphflow run (`export`, `plot`), a plugin that calls sys.exit on import, a malformed
entry_points.txt. Each ends in one message and its documented exit code, nothing left behind."""
import os
import subprocess
import warnings
from pathlib import Path

import pytest
import xarray as xr
from typer.testing import CliRunner

import broken_plugins
from sphflow.model import registry
from sphflow.cli.app import app
from test_output_faults import _read_only_folder
from test_registry import distribution, listed, on_path, sphflow  # noqa: F401 (on_path: a fixture)

ROOT = Path(__file__).resolve().parents[1]
CASE = ROOT / "cases/stretch.yaml"
SNAPSHOTS = ["--set", "discretization.resolution=10", "--set", "time.t_end=0.02", "--set", "output.every=0.01",
             "--set", "output.snapshots=true"]


def invoke(*args):
    return CliRunner().invoke(app, [str(a) for a in args])


def one_error(res, code=2) -> str:
    """The output of a refusal: exit ``code``, one error line (wrapped), no traceback."""
    assert res.exit_code == code, (res.exit_code, res.output)
    assert "Traceback" not in res.output and res.output.count("error:") == 1, res.output
    return " ".join(res.output.split())


@pytest.fixture(scope="module")
def snapshot_run(tmp_path_factory) -> Path:
    """A run of 100 particles with 3 snapshot frames."""
    out = tmp_path_factory.mktemp("snapshots")
    res = invoke("run", CASE, *SNAPSHOTS, "--out", out)
    assert res.exit_code == 0, res.output
    return out / "stretch.nc"


@pytest.fixture
def read_only(tmp_path):
    folder = _read_only_folder(tmp_path)
    yield folder
    if os.geteuid() == 0:
        subprocess.run(["umount", str(folder)])


@pytest.fixture
def small_disk(tmp_path):
    """A 12 KiB tmpfs: room for one frame of the snapshot run's VTK export, not for three."""
    if os.geteuid() != 0:
        pytest.skip("mounting a tmpfs needs root")
    folder = tmp_path / "small"
    folder.mkdir()
    if subprocess.run(["mount", "-t", "tmpfs", "-o", "size=12k", "tmpfs", str(folder)],
                      capture_output=True).returncode != 0:
        pytest.skip("mounting a tmpfs is not permitted here")
    yield folder
    subprocess.run(["umount", str(folder)])


# --- outputs that cannot be written ----------------------------------------------------------

def test_analyze_surface_into_an_existing_folder_is_refused_and_leaves_nothing(tmp_path):
    """Before: 'internal error: IsADirectoryError: ... Is a directory: 'X.part' -> 'X'' (exit 1)
    and X.part left beside the folder."""
    folder = tmp_path / "existing"
    folder.mkdir()
    msg = one_error(invoke("analyze", "surface", "--out", folder, "--points", "5"))
    assert f"--out {folder}: is a folder" in msg
    assert sorted(p.name for p in tmp_path.iterdir()) == ["existing"] and not list(folder.iterdir())


@pytest.mark.parametrize("option", ["--out", "--plot"])
def test_analyze_surface_into_a_read_only_folder_is_refused_and_leaves_nothing(tmp_path, read_only, option):
    """Before: 'internal error: PermissionError/OSError: ... X.part' (exit 1)."""
    args = {"--out": tmp_path / "s.nc", "--plot": tmp_path / "s.png", option: read_only / f"s{option[2:]}"}
    msg = one_error(invoke("analyze", "surface", "--points", "5", *(a for kv in args.items() for a in kv)))
    assert f"{option} {read_only}/s" in msg and "cannot write in" in msg
    assert not list(read_only.iterdir()) and not (tmp_path / "s.nc").exists()


def test_analyze_profile_into_an_existing_folder_is_refused_before_any_work(tmp_path):
    """A guard, passing before too: profile now shares surface's checks of its outputs."""
    folder = tmp_path / "existing"
    folder.mkdir()
    msg = one_error(invoke("analyze", "profile", CASE, "--out", folder, "--plot", tmp_path / "p.png"))
    assert f"--out {folder}: is a folder" in msg
    assert sorted(p.name for p in tmp_path.iterdir()) == ["existing"]


def test_export_into_a_read_only_folder_is_bad_input(snapshot_run, read_only):
    """Before: 'internal error: OSError: [Errno 30] Read-only file system: .../stretch.pvd' (exit 1).
    Exit 2: the folder is refused before any file is written."""
    msg = one_error(invoke("export", snapshot_run, "--vtk", read_only))
    assert f"--vtk {read_only}: cannot write there" in msg


def test_export_that_runs_out_of_space_part_way_is_an_io_error_and_keeps_whole_frames(snapshot_run, small_disk):
    """The folder could be written, the disk filled after one frame: exit 4 (the output could
    not be written, not a mistake in the command); that frame is kept whole, no .pvd, no
    half-written file."""
    msg = one_error(invoke("export", snapshot_run, "--vtk", small_disk), code=4)
    assert str(small_disk) in msg and "No space left on device" in msg
    assert sorted(p.name for p in small_disk.iterdir()) == ["stretch_0000.vtu"]
    whole = invoke("export", snapshot_run, "--vtk", small_disk.parent / "roomy")
    assert whole.exit_code == 0, whole.output
    assert (small_disk / "stretch_0000.vtu").read_bytes() == (small_disk.parent / "roomy/stretch_0000.vtu").read_bytes()


# --- a netCDF that is not a sphflow run -----------------------------------------------------

def edited(snapshot_run: Path, folder: Path, how: str) -> Path:
    with xr.open_dataset(snapshot_run) as run:
        ds = run.load()
    if how == "x without its dim axis":
        ds = ds.drop_vars("x").assign(x=ds["x"].isel(dim=0))
    elif how == "v transposed":
        ds = ds.drop_vars("v").assign(v=ds["v"].transpose("particle", "snapshot_time", "dim"))
    elif how == "a foreign file":
        ds = xr.Dataset({"x": (("time", "a", "b", "c"), ds["x"].values[..., None])}, coords={"time": ds.time.values})
    elif how == "energy over particles":
        ds = ds.assign(kinetic_energy=ds["rho"])
    path = folder / f"{how.replace(' ', '_')}.nc"
    ds.to_netcdf(path)
    return path


@pytest.mark.parametrize("how,name", [("x without its dim axis", "x"), ("v transposed", "v"), ("a foreign file", "x"),
                                      ("energy over particles", "kinetic_energy")])
def test_export_and_plot_of_a_dataset_with_other_dimensions_are_one_message(snapshot_run, tmp_path, how, name):
    """Before: 'internal error: IndexError: tuple index out of range', 'ValueError: could not
    broadcast ...', "KeyError: No variable named 'v'" (exit 1)."""
    path = edited(snapshot_run, tmp_path, how)
    commands = [("plot", path, "--out", tmp_path / "p.png")]
    if how != "energy over particles":  # export reads no energy
        commands.append(("export", path, "--vtk", tmp_path / "vtk"))
    for args in commands:
        msg = one_error(invoke(*args))
        assert f"{path}: not a sphflow run dataset" in msg and f"'{name}' has dimensions" in msg, (args, msg)
    assert not (tmp_path / "p.png").exists() and not (tmp_path / "vtk").exists()


# --- plugins that break sphflow's discovery ------------------------------------------------

@pytest.fixture
def exiting(tmp_path, on_path):
    """sphflow-exiting 0.1: a viscous operator whose module calls sys.exit on import."""
    root = distribution(tmp_path / "exiting", "sphflow-exiting", "0.1",
                        {"sphflow.viscous": ["exiting = exiting_plugin:OPERATOR"]})
    (root / "exiting_plugin.py").write_text(broken_plugins.EXITING_MODULE)
    return on_path(root)


def test_a_plugin_that_exits_on_import_is_broken_not_fatal(exiting):
    """Before: registry.names raised SystemExit('this plugin exits on import')."""
    with pytest.warns(registry.PluginWarning, match="'exiting'.*SystemExit: this plugin exits on import"):
        assert "morris" in registry.names("viscous") and "exiting" not in registry.names("viscous")
    with pytest.raises(registry.BrokenPlugin, match="SystemExit"):
        registry.get("viscous", "exiting")


def test_plugins_lists_a_plugin_that_exits_on_import_as_broken(exiting):
    """Before: `sphflow plugins` printed 'this plugin exits on import' and exited 1, no table."""
    status, reasons = listed(sphflow("plugins", env={**exiting, "COLUMNS": "200"}))
    assert status["exiting"] == ["broken"] and status["morris"] == ["ok"]
    assert reasons == ["sphflow.viscous 'exiting' (sphflow-exiting 0.1, exiting_plugin:OPERATOR): broken: loading it "
                       "raised SystemExit: this plugin exits on import"]


def test_did_you_mean_still_answers_beside_a_plugin_that_exits_on_import(exiting):
    """The suggestion loads every plugin of the group. Before: exit 1 with the plugin's words."""
    res = sphflow("validate", CASE, "--set", "physics.viscous=morri", env=exiting)
    assert res.returncode == 2 and "Traceback" not in res.stderr, res.stderr
    assert "did you mean 'morris'" in res.stderr and "PluginWarning" in res.stderr and "'exiting'" in res.stderr


def test_a_ctrl_c_while_a_plugin_imports_is_not_swallowed(tmp_path, on_path):
    """A guard, passing before too: catching SystemExit must not catch a Ctrl-C as well."""
    root = distribution(tmp_path / "ctrl_c", "sphflow-ctrl-c", "0.1", {"sphflow.viscous": ["ctrl_c = ctrl_c_plugin:OP"]})
    (root / "ctrl_c_plugin.py").write_text(broken_plugins.CTRL_C_MODULE)
    on_path(root)
    with pytest.raises(KeyboardInterrupt):
        registry.get("viscous", "ctrl_c")


@pytest.fixture
def malformed(tmp_path, on_path):
    """sphflow-malformed 0.2, whose entry_points.txt has a line outside any group and a group
    header without its bracket."""
    root = distribution(tmp_path / "malformed", "sphflow-malformed", "0.2", {})
    entry_points = root / "sphflow_malformed-0.2.dist-info" / "entry_points.txt"
    entry_points.write_text(broken_plugins.MALFORMED_ENTRY_POINTS)
    return on_path(root), entry_points


def test_a_malformed_entry_points_file_warns_naming_the_distribution_the_file_and_the_lines(malformed):
    """Before: 'lost' and 'also_lost' vanished without a word."""
    _, entry_points = malformed
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        kernels = registry.names("kernel")
        registry.names("viscous")  # one warning a process, not one a group
    messages = [str(w.message) for w in caught if issubclass(w.category, registry.PluginWarning)]
    assert len(messages) == 1, messages
    [message] = messages
    assert "sphflow-malformed 0.2" in message and str(entry_points) in message
    for line in ("line 1 'lost = broken_plugins:SIGN_FLIP'", "line 2 '[sphflow.viscous'",
                 "line 3 'also_lost = broken_plugins:ASYMMETRIC'"):
        assert line in message, message
    assert "kept" in kernels  # what could be read is still found (and checked: it is a valid kernel object)


def test_plugins_shows_the_warning_of_a_malformed_entry_points_file(malformed):
    env, entry_points = malformed
    res = sphflow("plugins", env={**env, "COLUMNS": "200"})
    assert res.returncode == 0 and "Traceback" not in res.stderr, res.stderr
    assert "PluginWarning" in res.stderr and "sphflow-malformed 0.2" in res.stderr and str(entry_points) in res.stderr
