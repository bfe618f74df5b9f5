"""sphflow export / plot / schema (sphflow/cli/outputs.py), through a local typer app so the tests
do not depend on how sphflow.cli.app registers them; tiny runs made in-process."""
import json
import re
import struct
from pathlib import Path

import numpy as np
import pytest
import typer
import xarray as xr
import yaml
from typer.testing import CliRunner

from sphflow.cli import outputs as cli_outputs
from sphflow.model import registry
from sphflow.case.load import load_case
from sphflow.io.output import snapshots
from sphflow.model.compose import compose
from sphflow.run.runs import run_case

ROOT = Path(__file__).resolve().parents[1]
app = typer.Typer()
for command in (cli_outputs.export, cli_outputs.plot, cli_outputs.schema):
    app.command()(command)


def invoke(*args):
    return CliRunner().invoke(app, [str(a) for a in args])


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """(with snapshots, without) of the stretching square at L/dx = 8 to t = 0.02."""
    out = {}
    for snapshots in (True, False):
        folder = tmp_path_factory.mktemp(f"snapshots_{snapshots}")
        case = load_case(ROOT / "cases" / "stretch.yaml", {
            "discretization.resolution": 8, "time.t_end": 0.02, "output.every": 0.01, "output.snapshots": snapshots})
        out[snapshots] = run_case(compose(case), folder).path
    return out


def bad(result, *words):
    assert result.exit_code == 2, (result.exit_code, result.output)
    message = " ".join(result.stderr.split())
    assert "Traceback" not in result.output and message.startswith("error:"), message
    for w in words:
        assert w in message, message
    return message


def appended_points(vtu: Path) -> np.ndarray:
    """The first appended array of a pyevtk .vtu (raw encoding, UInt64 header): the points (n, 3)."""
    data = vtu.read_bytes()
    start = data.index(b'<AppendedData encoding="raw">')
    start = data.index(b"_", start) + 1
    (nbytes,) = struct.unpack("<Q", data[start:start + 8])
    return np.frombuffer(data[start + 8:start + 8 + nbytes], dtype="<f8").reshape(-1, 3)


def test_export_writes_a_pvd_time_series_of_the_snapshots(runs, tmp_path):
    res = invoke("export", runs[True], "--vtk", tmp_path / "vtk")
    assert res.exit_code == 0, res.output
    pvd = Path(res.stdout.strip().splitlines()[-1])
    assert pvd == tmp_path / "vtk" / "stretch.pvd"
    entries = re.findall(r'timestep="([^"]+)"[^>]*file="([^"]+)"', pvd.read_text())
    with xr.open_dataset(runs[True]) as ds:
        snaps = snapshots(ds)
        assert [float(t) for t, _ in entries] == pytest.approx(snaps.snapshot_time.values.tolist())
        for k, (_, name) in enumerate(entries):
            vtu = pvd.parent / name
            head = vtu.read_bytes()[:4000].decode("latin-1")
            assert f'NumberOfPoints="{ds.sizes["particle"]}"' in head
            for field in ("velocity", "speed", "rho", "p"):
                assert f'Name="{field}"' in head
            points = appended_points(vtu)
            np.testing.assert_array_equal(points[:, :2], snaps.x.values[k])
            assert (points[:, 2] == 0).all()


def test_export_refuses_a_run_without_snapshots_and_missing_files(runs, tmp_path):
    bad(invoke("export", runs[False], "--vtk", tmp_path / "v"), "kept no particle snapshots", "output.snapshots: true")
    assert not (tmp_path / "v").exists()
    bad(invoke("export", tmp_path / "nope.nc", "--vtk", tmp_path / "v"), "no such file")
    bad(invoke("export", ROOT / "README.md", "--vtk", tmp_path / "v"), "cannot be read as a netCDF run dataset")
    (tmp_path / "file").write_text("x")
    bad(invoke("export", runs[True], "--vtk", tmp_path / "file"), "is a file")


def test_plot_with_and_without_snapshots(runs, tmp_path):
    for snapshots, field in ((True, "p"), (False, "speed")):
        out = tmp_path / f"plot_{snapshots}.png"
        res = invoke("plot", runs[snapshots], "--out", out, "--field", field)
        assert res.exit_code == 0, res.output
        assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert ("energy histories only" in res.stderr) == (not snapshots)


def test_plot_bad_input(runs, tmp_path):
    bad(invoke("plot", runs[True], "--out", tmp_path / "a.xyz"), "unknown image format")
    bad(invoke("plot", runs[True], "--out", tmp_path), "is a folder")
    bad(invoke("plot", runs[True], "--out", tmp_path / "a.png", "--field", "vorticity"), "--field vorticity")
    bad(invoke("plot", runs[True], "--out", tmp_path / "a.png", "--field", "vz"), "2D")
    bad(invoke("plot", tmp_path / "missing.nc", "--out", tmp_path / "a.png"), "no such file")


def test_schema_accepts_the_shipped_cases_and_rejects_mistakes():
    jsonschema = pytest.importorskip("jsonschema")
    res = invoke("schema")
    assert res.exit_code == 0
    schema = json.loads(res.stdout)
    jsonschema.Draft202012Validator.check_schema(schema)
    validator = jsonschema.Draft202012Validator(schema)
    for path in sorted((ROOT / "cases").glob("*.yaml")):
        errors = [e.message for e in validator.iter_errors(yaml.safe_load(path.read_text()))]
        assert not errors, (path.name, errors)
    case = yaml.safe_load((ROOT / "cases" / "stretch.yaml").read_text())
    for viscous, ok in (("morris", True), ({"name": "morris", "eps": 0.0}, True), (None, True),
                        ({"name": "artificial", "alpha": 0.1, "switch": False}, True),
                        ("moris", False), ({"name": "morris", "epz": 0.1}, False), ({"eps": 0.1}, False)):
        case["physics"]["viscous"] = viscous
        assert validator.is_valid(case) == ok, viscous
    viscous = schema["$defs"]["Physics"]["properties"]["viscous"]
    assert viscous["anyOf"][0]["enum"] == registry.names("viscous")
    case["physics"]["viscous"] = "monaghan_gingold"
    for key, value, ok in (("pressure_gradient", "monaghan", True), ("pressure_gradient", None, True),
                           ("continuity", "mass", True), ("continuity", "volume", True),
                           ("pressure_gradient", "monaghann", False), ("continuity", {"name": "mass", "x": 1}, False)):
        named = {**case, "physics": {**case["physics"], key: value}}
        assert validator.is_valid(named) == ok, (key, value)


# --- a dataset of the layout before snapshots had their own time axis --------------------------
# written by sphflow at 94d1fed (the last commit with that layout): `sphflow run cases/stretch.yaml
# --set discretization.resolution=6 --set time.t_end=0.02 --set output.every=0.01
# --set output.snapshots=true --set output.snapshot_every=0.02`: frames at t = 0, 0.01, 0.02, its
# snapshots on the frames' time at 0 and 0.02, NaN at 0.01
OLD_LAYOUT = ROOT / "tests" / "data" / "snapshots_on_frames_94d1fed.nc"


def test_the_old_layout_reads_as_snapshots_on_their_own_axis():
    with xr.open_dataset(OLD_LAYOUT) as ds:
        assert ds.x.dims == ("time", "particle", "dim") and np.isnan(ds.x.values[1]).all()  # the old layout
        snaps = snapshots(ds)
        assert snaps.x.dims == ("snapshot_time", "particle", "dim")
        assert snaps.snapshot_time.values.tolist() == [0.0, 0.02]
        np.testing.assert_array_equal(snaps.x.values, ds.x.values[[0, 2]])
        np.testing.assert_array_equal(snaps.p.values, ds.p.values[[0, 2]])
        assert (snaps.particle_set.values == 0).all()


def test_export_and_plot_read_the_old_layout(tmp_path):
    res = invoke("export", OLD_LAYOUT, "--vtk", tmp_path / "vtk")
    assert res.exit_code == 0, res.output
    entries = re.findall(r'timestep="([^"]+)"', Path(res.stdout.strip().splitlines()[-1]).read_text())
    assert [float(t) for t in entries] == [0.0, 0.02]
    res = invoke("plot", OLD_LAYOUT, "--out", tmp_path / "old.png", "--field", "p")
    assert res.exit_code == 0 and "energy histories only" not in res.stderr, res.output


def test_snapshots_have_their_own_time_axis(tmp_path):
    """A snapshot interval that is not a multiple of the frames': snapshots at its multiples and
    t_end, frames at theirs, each on its own axis with no fill between."""
    case = load_case(ROOT / "cases" / "stretch.yaml", {
        "discretization.resolution": 6, "time.t_end": 0.02, "output.every": 0.01, "output.snapshots": True,
        "output.snapshot_every": 0.015})
    with xr.open_dataset(run_case(compose(case), tmp_path).path) as ds:
        assert ds.time.values.tolist() == [0.0, 0.01, 0.02]
        assert ds.snapshot_time.values.tolist() == [0.0, 0.015, 0.02]
        assert np.isfinite(ds.x.values).all() and np.isfinite(ds.p.values).all()
        assert not np.array_equal(ds.x.values[1], ds.x.values[0])
