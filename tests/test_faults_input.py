"""Faults a hostile new user found (issue 20, part 4): each ends in one clear message and its
documented exit code, before any work where the input is at fault, and never loses what was written."""
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import xarray as xr

from support import SPHFLOW, run_progress, signal_after_frames, sphflow

STRETCH = "cases/stretch.yaml"
SMALL = ["--set", "discretization.resolution=10", "--set", "time.t_end=0.05", "--set", "output.every=0.01"]


def refused(res, *words):
    """Exit 2 with one message (no traceback, no 'internal error') holding every word."""
    assert res.returncode == 2, (res.returncode, res.stderr)
    assert "Traceback" not in res.stderr and "internal error" not in res.stderr, res.stderr
    for word in words:
        assert word in res.stderr, (word, res.stderr)


def sets(*pairs):
    return [a for p in pairs for a in ("--set", p)]


# -- 1. fluid.nu = 0 ------------------------------------------------------------------------------
@pytest.mark.parametrize("case", ["cases/stretch.yaml", "cases/rotating_patch.yaml"])
def test_an_inviscid_run_of_a_scene_that_allows_it_completes(tmp_path, case):
    """nu = 0 (documented as inviscid) divided by zero in the square's continuum reference and in
    the reference diagnostic's viscous-power error (exit 1, internal error); the run now completes,
    its viscous power error NaN (undefined against an exact rate of 0), its energy finite."""
    res = sphflow("run", case, "--out", tmp_path, *SMALL, *sets("fluid.nu=0"))
    assert res.returncode == 0, res.stderr
    with xr.open_dataset(res.stdout.strip().splitlines()[-1]) as ds:
        assert ds.attrs["status"] == "completed" and ds.sizes["time"] == 6
        assert bool(ds.kinetic_energy.notnull().all()) and bool(ds.viscous_power_error.isnull().all())


@pytest.mark.parametrize("case", ["poiseuille", "couette", "cavity", "taylor_green", "standing_wave"])
def test_an_inviscid_case_of_a_scene_that_needs_a_viscosity_is_refused_by_validate(case):
    """These scenes' references need nu > 0 (a Reynolds number, an exact viscous solution): they
    raised ZeroDivisionError or a plugin's ValueError (exit 1) after up to 38 s of running; now
    compose refuses them, so `validate` does too."""
    refused(sphflow("validate", f"cases/{case}.yaml", *sets("fluid.nu=0")), "key 'fluid.nu'", "0 (inviscid)",
            "needs a viscosity", "give fluid.nu > 0")


def test_an_inviscid_couette_run_is_refused_before_any_work(tmp_path):
    res = sphflow("run", "cases/couette.yaml", "--out", tmp_path, *sets("fluid.nu=0"))
    refused(res, "needs a viscosity")
    assert not list(tmp_path.iterdir())


# -- 2. a kernel support larger than the body -----------------------------------------------------
def test_a_kernel_support_larger_than_the_body_is_refused_with_its_numbers(tmp_path):
    """h/dx = 10 at resolution 20: support radius 3 h = 1.5 m on a 1 m square. It ran (exit 0) with
    a 68% energy error; now both validate and run refuse it, naming the radius and the size."""
    bad = sets("discretization.resolution=20", "discretization.h_over_dx=10")
    refused(sphflow("validate", STRETCH, *bad), "key 'discretization.h_over_dx'", "support radius 3 h = 1.5 m",
            "larger than the body, 1 m along x", "at least 30")
    refused(sphflow("run", STRETCH, "--out", tmp_path, *bad), "support radius")
    assert not list(tmp_path.iterdir())


def test_a_support_as_wide_as_the_body_along_a_periodic_axis_is_left_to_the_period_check():
    """The channel's extent along its periodic x is its period: the extent check skips it, so the
    refusal is the period's own (three supports), not a wrong claim about the body."""
    res = sphflow("validate", "cases/poiseuille.yaml", *sets("discretization.resolution=10"))
    refused(res, "period")
    assert "larger than the body" not in res.stderr


# -- 6. duplicate keys and alias bombs in YAML -----------------------------------------------------
def test_a_duplicate_key_is_named_with_its_lines(tmp_path):
    path = tmp_path / "case.yaml"
    path.write_text("name: a\nscene:\n  name: square_patch\n  L: 1.0\n  L: 2.0\n")
    res = sphflow("validate", path)
    refused(res, f"{path}:5: duplicate key 'scene.L'", "line 4, column 3", "line 5, column 3")
    assert "tagged value" not in res.stderr


def test_an_alias_bomb_is_named_as_aliases(tmp_path):
    path = tmp_path / "case.yaml"
    rows = ["a: &a [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]"] + [
        f"{b}: &{b} [{', '.join(['*' + a] * 10)}]" for a, b in zip("abcde", "bcdef")]
    path.write_text("\n".join(rows) + "\n")
    res = sphflow("validate", path)
    refused(res, "YAML aliases", "more than 100000 values")
    assert "tagged value" not in res.stderr


# -- 3. signals: SIGHUP, and stop handlers from the first line --------------------------------------
def test_the_console_script_installs_the_stop_handlers_before_any_slow_import():
    """SIGTERM in the first ~0.6 s of a run killed it (exit 143): the handlers came after the imports.
    The console script now enters through sphflow.run.stopping, which imports only the standard
    library and installs the handlers of SIGINT, SIGTERM and SIGHUP before importing the CLI."""
    from importlib.metadata import entry_points

    (script,) = entry_points(group="console_scripts", name="sphflow")
    assert script.value == "sphflow.run.stopping:main"
    probe = "import sys, sphflow.run.stopping as s; print(sorted(m for m in ('numpy', 'numba', 'typer', 'pydantic') " \
            "if m in sys.modules), [x.name for x in s.SIGNALS])"
    res = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, timeout=60)
    assert res.stdout.split("]", 1)[0] == "[" and "SIGHUP" in res.stdout and "SIGTERM" in res.stdout, res


def _caught_signals(pid: int) -> int:
    """The mask of signals process ``pid`` has handlers for (SigCgt of /proc/PID/status)."""
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("SigCgt:"):
            return int(line.split()[1], 16)
    return 0


def test_sigterm_the_moment_it_is_caught_ends_as_interrupted_with_nothing_half_written(tmp_path):
    """Sent as soon as the process has a SIGTERM handler (during its imports), the signal ends it
    with exit 130 and one message; no .part dataset or lock is left behind."""
    proc = subprocess.Popen([str(SPHFLOW), "run", STRETCH, "--out", str(tmp_path), *SMALL],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    bit = 1 << (signal.SIGTERM - 1)
    deadline = time.time() + 120
    while proc.poll() is None and not _caught_signals(proc.pid) & bit and time.time() < deadline:
        time.sleep(0.001)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    assert "interrupted" in err and "Traceback" not in err, err
    assert not list(tmp_path.glob("*.part")) and not list(tmp_path.glob("*.lock"))


# -- 4. a stop reaches inside a step and into the set-up --------------------------------------------
def _model(*pairs):
    from sphflow.model.compose import compose
    from sphflow.case.load import load_case
    from sphflow.case.overrides import parse_overrides

    return compose(load_case(STRETCH, parse_overrides(["discretization.resolution=10", "time.t_end=0.05",
                                                       "output.every=0.01", *pairs])))


def test_a_stop_asked_during_a_step_abandons_that_step():
    """The stop was polled only after whole steps (a long step: 140 s late). Asked once the first
    step's first right-hand side has run, the run now ends before the step completes: no step
    counted, frame 0 only, and the evaluation count back to that of frame 0 (nothing of the
    abandoned step remains)."""
    from sphflow.run.simulation import Simulation

    sim = Simulation(_model())
    frames = []
    outcome = sim.run(lambda frame, index: frames.append(index), should_stop=lambda: sim.rhs_fn.evaluations >= 2)
    assert outcome.status == "interrupted" and "abandoned" in outcome.message
    assert outcome.steps == 0 and frames == [0] and sim.rhs_fn.evaluations == 1


def test_a_stop_asked_during_set_up_ends_it_before_the_first_particle_is_built():
    from sphflow.run.simulation import Simulation
    from sphflow.run.stopping import Interrupted

    with pytest.raises(Interrupted, match="before building the particles"):
        Simulation(_model(), should_stop=lambda: True)


def test_a_run_stopped_inside_a_step_resumes_to_the_uninterrupted_result_bit_for_bit(tmp_path):
    """Stopped at the 41st poll (inside the fifth step, between right-hand sides), the run ends as
    interrupted; resumed from its last checkpoint it gives the dataset of a run never stopped."""
    from sphflow.case.load import load_case
    from sphflow.case.overrides import parse_overrides
    from sphflow.model.compose import compose
    from sphflow.run.runs import run_case

    model = compose(load_case(STRETCH, parse_overrides(["discretization.resolution=10", "time.t_end=0.1",
                                                        "output.every=0.01"])))
    full = run_case(model, tmp_path / "full")
    polls = iter(range(10**6))
    cut = run_case(model, tmp_path / "cut", should_stop=lambda: next(polls) >= 40)
    assert cut.status == "interrupted" and "abandoned" in cut.message, cut.message
    resumed = run_case(model, tmp_path / "cut", resume=True)
    assert full.status == resumed.status == "completed"
    with xr.open_dataset(full.path) as a, xr.open_dataset(resumed.path) as b:
        xr.testing.assert_identical(a.drop_attrs(), b.drop_attrs())
        assert a.attrs["rhs_evaluations"] == b.attrs["rhs_evaluations"]


# -- 7. the progress file and `sphflow status` ------------------------------------------------------
def test_a_run_keeps_a_progress_file_that_status_reads(tmp_path):
    res = sphflow("run", STRETCH, "--out", tmp_path, *SMALL)
    assert res.returncode == 0, res.stderr
    record = run_progress(tmp_path / "stretch.nc")
    assert record["status"] == "completed" and record["frames"] == 6 and record["t"] == record["t_end"] == 0.05
    assert record["dataset"] == str(tmp_path / "stretch.nc") and not list(tmp_path.glob("*.tmp"))
    for target in ("stretch.nc", "stretch.progress.json"):
        shown = sphflow("status", tmp_path / target)
        assert shown.returncode == 0, shown.stderr
        assert "completed: t = 0.05 / 0.05 s (100%)" in shown.stdout and "6 frames" in shown.stdout


def test_status_says_a_run_that_was_killed_is_not_running(tmp_path):
    """Killed (-9), the progress file still says running; no process holds the dataset's lock,
    which `status` tells, with the way on."""
    args = [str(SPHFLOW), "run", STRETCH, "--out", str(tmp_path), *sets("discretization.resolution=10",
                                                                         "time.t_end=100", "output.every=0.01")]
    assert signal_after_frames(args, tmp_path / "stretch.nc.part", 2, signal.SIGKILL) == -signal.SIGKILL
    shown = sphflow("status", tmp_path / "stretch.nc.part")
    assert shown.returncode == 0 and shown.stdout.startswith("running:"), shown
    assert "stopped without finishing" in shown.stdout and "--resume" in shown.stdout


def test_status_of_a_file_that_is_not_a_run_is_refused(tmp_path):
    refused(sphflow("status", tmp_path / "case.yaml"), "not a sweep folder")
    refused(sphflow("status", tmp_path / "x.nc"), "no progress file")
