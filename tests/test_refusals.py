"""Every refusal of a case, through `sphflow validate`, `sphflow run` and `sphflow sweep` alike.

REFUSALS holds one case for each refusal the code has (sphflow/model/checks.py, and the few compose
raises while deriving the model): both commands must exit 2 with the same one message, and a
sweep of that case must exit 2 before its first run starts (no sweep folder made). Before the
checks were one list, `validate` exited 0 on those marked MOVED (they were found only once
`run` had built the particles) and a sweep found them inside each child run (exit 1); those
marked NEW were not refused at all: `run` ended in an internal error (exit 1), and `validate` with
it (a force's parameters, which it computes) or exited 0 (a scene's reference, which it does not).
"""
from pathlib import Path

import pytest
from typer.testing import CliRunner

from sphflow.cli.app import app
from test_registry import distribution, on_path  # noqa: F401 (on_path: a fixture)

ROOT = Path(__file__).resolve().parents[1]
STRETCH, CUBE, TG, CAVITY = "cases/stretch.yaml", "cases/stretch_cube.yaml", "cases/taylor_green.yaml", "cases/cavity.yaml"
TANK, POISEUILLE, WAVE = "cases/hydrostatic_tank.yaml", "cases/poiseuille.yaml", "cases/standing_wave.yaml"
DAM3D = "cases/dam_break_3d.yaml"
SMALL = ("discretization.resolution=20",)
GRAVITY_X = "physics.forces=[{name: gravity, g: [1.0, 0.0]}]"
PROBE = "output.diagnostics=[{{name: pressure_probe, points: {}}}]"

# (id, case, --set overrides, words of the message); ids ending in MOVED or NEW are described above
REFUSALS = [
    ("scene refuses its options", STRETCH, ("scene.name=spacing_raises",), "refused these options"),
    ("scene spacing is zero", STRETCH, ("scene.name=zero_spacing",), "particle spacing dx = 0"),
    ("more particles than int32", STRETCH, ("discretization.resolution=50000",), "exceed the 2^31"),
    ("scene cannot count", STRETCH, ("scene.name=count_raises",), "cannot count its particles"),
    ("period of the wrong length", TG, ("physics.boundaries.0.period=[1.0]",), "period has 1 entries"),
    ("kernel without the dimension", CUBE, ("discretization.kernel=planar_gaussian",), "supports dims (2,)"),
    ("h/dx too small", STRETCH, ("discretization.h_over_dx=0.5",), "is too small for 'gaussian'"),
    ("equilibrium force missing", TANK, ("physics.forces=[]",) + SMALL, "in equilibrium with the body force"),
    ("reference needs its boundary", WAVE, ("physics.boundaries.0.slip=free_slip",), "gives its reference"),
    ("inviscid where a viscosity is needed", CAVITY, ("fluid.nu=0",), "needs a viscosity"),
    ("diagnostic options that do not fit the case NEW", STRETCH,
     ("output.diagnostics=[{name: pressure_probe, points: [[0.1, 0.2, 0.3]]}]",), "3 coordinates for a 2D case"),
    ("diagnostic needs a scene hook", STRETCH, ("output.diagnostics=[{name: ghia_deviation}]",),
     "needs the scene's ghia_tables"),
    ("two periodic handlers", TG, ("physics.boundaries=[{name: periodic, period: [1.0, 1.0]}, "
                                   "{name: periodic, period: [1.0, 1.0]}]",), "2 periodic handlers"),
    ("walls without a handler", CAVITY, ("physics.boundaries=[]",) + SMALL, "names no wall handler"),
    ("period not the scene's", POISEUILLE, ("physics.boundaries.1.period=[1.1e-3, null]",), "0.0011"),
    ("more memory than the machine", CUBE, ("discretization.resolution=1200",), "GiB, more than this machine"),
    ("too few particles", STRETCH, ("discretization.resolution=2",), "too few for the gaussian kernel"),
    ("frames closer than a step", STRETCH, ("output.every=1e-12", "time.t_end=1e-11"), "record less often"),
    ("too many steps", STRETCH, ("time.t_end=1e9",), "steps are allowed"),
    ("support larger than the body", STRETCH, SMALL + ("discretization.h_over_dx=10",), "larger than the body"),
    ("handler refuses the domain", STRETCH, ("physics.boundaries=[{name: dummy_wall}]",), "no wall particles"),
    ("walls too thin", TANK, ("scene.wall_layers=2",) + SMALL, "thinner than the kernel support"),
    ("period too short for the kernel", POISEUILLE, ("discretization.resolution=10",), "three kernel supports"),
    ("force does not fit the dimension NEW", STRETCH, ("physics.forces=[{name: gravity, g: [1.0, 0.0, 0.0]}]",),
     "g has 3 entries for a 2D scene"),
    ("wall moving through itself MOVED", CAVITY, ("scene.name=through_lid",) + SMALL, "not tangent to it"),
    ("moving wall without a normal MOVED", CAVITY, ("scene.name=lid_without_normal",) + SMALL, "gives no normal"),
    ("mirroring walls without normals", TANK, ("scene.name=tank_without_normals", "physics.boundaries.0.slip=mirrored")
     + SMALL, "needs every wall particle's unit normal"),
    ("shifting integrator without reset MOVED", TG, ("time.integrator=kdk_no_reset",) + SMALL, "has no reset()"),
    ("shifting at a free surface MOVED", STRETCH, ("physics.shifting=fickian",) + SMALL, "does not treat a free surface"),
    ("no reference for these options NEW", WAVE, ("fluid.nu=1.0",), "the wave may be overdamped"),
    ("no Ghia table at this Re MOVED", CAVITY, ("fluid.nu=0.0025",) + SMALL, "no Ghia et al. table at Re = 400"),
    ("force along a periodic axis MOVED", TG, (GRAVITY_X,) + SMALL, "accelerate forever"),
    ("super time stepping cannot reach the step", STRETCH,
     ("discretization.resolution=160", "time.integrator={name: kdk_rkl2, max_stages: 3}"), "raise max_stages to at least 4"),
    ("step integrals with a super-stepping integrator", CAVITY, SMALL + ("time.integrator=kdk_rkl2",),
     "evaluates some off the trajectory"),
    # the tank: 2 m by 1 m of water, dx = 0.05 m at resolution 20 (the floor's first layer 0.025 m below it)
    ("pressure probe outside the domain NEW", TANK, (PROBE.format("[[1.0, 3.0]]"),) + SMALL, "outside the domain"),
    ("pressure probe inside a wall NEW", TANK, (PROBE.format("[[1.01, -0.03]]"),) + SMALL, "inside a wall"),
    ("surge front on a column the experiments did not measure NEW", "cases/dam_break_impact.yaml",
     ("output.diagnostics=[surge_front]", "discretization.resolution=40", "output.snapshot_every=null"),
     "of columns 2L high (n^2 = 2)"),
    ("surge front on a scene without a floor", STRETCH, ("output.diagnostics=[surge_front]",) + SMALL,
     "'surge_front' needs the scene's dam_geometry"),
    # the 3D slab at L/dx 20: dx = 7.3 mm, 4 wall layers; side walls need 8 spacings between them
    ("side walls nearer than two kernel supports", DAM3D, ("scene.depth=0.0511", "scene.spanwise=walls",
     "physics.boundaries=[{name: dummy_wall, nonnegative_pressure: true}]"), "at least two kernel supports deep"),
    ("periodic slab thinner than the neighbour search", DAM3D, ("scene.depth=0.0511",
     "physics.boundaries.1.period=[0.0, 0.0, 0.0511]"), "three kernel supports"),
    ("a 3D dam break without its depth", DAM3D, ("scene.depth=null",), "needs the slab's spanwise depth"),
    ("a spanwise depth on the plane dam break", "cases/dam_break.yaml", ("scene.depth=0.1022",),
     "scene.depth is the 3D slab's"),
]


@pytest.fixture
def refusing(tmp_path, on_path):
    """The plugins of tests/refusing_plugins.py, installed as a distribution."""
    on_path(distribution(tmp_path / "site", "sphflow-refusing", "0.1", {
        "sphflow.scenes": [f"{name} = refusing_plugins:{name.upper()}"
                           for name in ("through_lid", "lid_without_normal", "tank_without_normals", "spacing_raises",
                                        "zero_spacing",
                                       "count_raises")],
        "sphflow.kernels": ["planar_gaussian = refusing_plugins:PLANAR_KERNEL"],
        "sphflow.integrators": ["kdk_no_reset = refusing_plugins:NoReset"]}))


def invoke(*args):
    return CliRunner().invoke(app, [str(a) for a in args])


def the_refusal(res, words: str) -> str:
    """The one message of a bad-input exit (2), which must name ``words``."""
    assert res.exit_code == 2, (res.exit_code, res.output)
    assert "Traceback" not in res.output and res.output.count("error:") == 1, res.output
    message = " ".join(res.output.split())
    assert words in message, message
    return message


def overrides(sets) -> list[str]:
    return [a for s in sets for a in ("--set", s)]


@pytest.mark.parametrize("case, sets, words", [row[1:] for row in REFUSALS], ids=[row[0] for row in REFUSALS])
def test_validate_and_run_refuse_alike(tmp_path, refusing, monkeypatch, case, sets, words):
    monkeypatch.chdir(ROOT)
    validated = the_refusal(invoke("validate", case, *overrides(sets)), words)
    ran = the_refusal(invoke("run", case, "--out", tmp_path / "out", *overrides(sets)), words)
    assert ran == validated
    assert not (tmp_path / "out").exists() or not list((tmp_path / "out").iterdir())


@pytest.mark.parametrize("case, sets, words", [row[1:] for row in REFUSALS], ids=[row[0] for row in REFUSALS])
def test_a_sweep_refuses_before_its_first_run(tmp_path, refusing, case, sets, words):
    """A sweep of the refused run (short, so that a sweep that did start it would not take long):
    exit 2 with the refusal, and no sweep folder, so nothing ran."""
    given = dict(s.split("=", 1) for s in sets)
    key, value = next(iter(given.items()))
    rest = {"time.t_end": "0.02", "output.every": "0.01", **given}
    del rest[key]
    sweep = tmp_path / "refused.yaml"
    sweep.write_text(f"base: {ROOT / case}\nset:\n" + "".join(f"  {k}: {v}\n" for k, v in rest.items())
                     + f"zip:\n  - {key}: [{value}]\n")
    out = tmp_path / "sweep"
    the_refusal(invoke("sweep", sweep, "--out", out), words)
    assert not out.exists()
