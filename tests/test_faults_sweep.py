"""Faults a hostile new user found in `sphflow sweep`, `status` and `report` (issue 20, part 4):
a stop signal, a grid too big to start unasked, a base that is itself a sweep file, a manifest
of the wrong shape. Each ends in one message and its documented exit code, and loses nothing."""
import json
import os
import signal
import subprocess
import time
from pathlib import Path

import netCDF4
import pytest

from typer.testing import CliRunner

from sphflow.cli.app import app
from sphflow.sweep.manifest import Manifest
from sphflow.sweep.spec import load_sweep
from support import SPHFLOW

ROOT = Path(__file__).resolve().parents[1]
BASE = ROOT / "cases/stretch.yaml"
TINY = "set: {discretization.resolution: 10, time.t_end: 0.01}\n"


def sweep_file(folder: Path, body: str, name: str = "sweep.yaml") -> Path:
    path = folder / name
    path.write_text(f"base: {BASE}\n{body}")
    return path


def invoke(*args):
    """The CLI in this process (a refusal needs no fresh one)."""
    return CliRunner().invoke(app, [str(a) for a in args])


def one_error(res) -> str:
    """The output of a refusal: exit 2, one error line (wrapped), no traceback."""
    assert res.exit_code == 2, (res.exit_code, res.output)
    assert "Traceback" not in res.output and res.output.count("error:") == 1, res.output
    return " ".join(res.output.split())


# --- a stop signal -------------------------------------------------------------------------

def stop_sweep(folder: Path) -> Path:
    """Two runs on one worker: a quick one that completes, then one far too long to finish."""
    return sweep_file(folder, "set: {discretization.resolution: 10}\n"
                              "zip:\n  - time.t_end: [0.01, 1000]\n    output.every: [0.005, 0.5]\n")


def wait_for(condition, what: str, proc: subprocess.Popen, seconds: float = 300) -> None:
    deadline = time.time() + seconds
    while not condition():
        assert proc.poll() is None, f"the sweep ended (exit {proc.returncode}) before {what}"
        assert time.time() < deadline, f"no {what} after {seconds} s"
        time.sleep(0.1)


def manifest_says(out: Path, *statuses: str) -> bool:
    try:
        return [r["status"] for r in json.loads((out / "manifest.json").read_text())["runs"]] == list(statuses)
    except (OSError, ValueError):  # not written yet
        return False


def the_long_run(out: Path) -> str:
    return list(Manifest.load(out).runs)[1]


def in_session(session: int) -> list[int]:
    """PIDs of the processes of a session: the sweep's workers and runs have process groups of
    their own, but stay in its session."""
    pids = []
    for entry in Path("/proc").iterdir():
        try:
            if entry.name.isdigit() and int((entry / "stat").read_text().rsplit(")", 1)[1].split()[3]) == session:
                pids.append(int(entry.name))
        except (OSError, IndexError):  # it exited meanwhile
            pass
    return pids


def signalled(cmd: list, out: Path, send, ready) -> subprocess.CompletedProcess:
    """Run ``cmd`` in a session of its own, ``send(proc)`` once ``ready(proc)``; its result,
    once every process of the session has ended (the pool's workers end just after the sweep).
    Whatever is left is killed: the sweep, and with it (PR_SET_PDEATHSIG) its workers and runs."""
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True)
    try:
        ready(proc)
        send(proc)
        stdout, stderr = proc.communicate(timeout=120)  # the runs stop within a step of the signal
        deadline = time.time() + 60
        while in_session(proc.pid) and time.time() < deadline:
            time.sleep(0.1)
        assert not in_session(proc.pid), "processes of the sweep outlived it"
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
    return subprocess.CompletedProcess(cmd, proc.returncode, stdout, stderr)


def dataset_status(path: Path) -> str:
    with netCDF4.Dataset(path) as ds:
        return ds.getncattr("status")


def check_stopped(res, out: Path, name: str) -> None:
    """Exit 130 with one line naming the signal; each run in the manifest as its dataset says,
    the stopped one keeping its checkpoint for the resume; nothing half-written."""
    assert res.returncode == 130, (res.returncode, res.stderr)
    assert "Traceback" not in res.stderr and f"stopped by {name}" in res.stderr, res.stderr
    records = list(Manifest.load(out).runs.values())
    assert [r.status for r in records] == ["completed", "interrupted"], records
    assert [dataset_status(out / "runs" / f"{r.id}.nc") for r in records] == ["completed", "interrupted"]
    assert (out / "runs" / f"{records[1].id}.ckpt.npz").exists()
    assert not [p for p in out.rglob("*") if p.suffix in (".part", ".tmp")]


def first_run_done_and_second_recording(out: Path, proc) -> None:
    wait_for(lambda: manifest_says(out, "completed", "running"), "first run completed", proc)
    wait_for(lambda: (out / "runs" / f"{the_long_run(out)}.ckpt.npz").exists(), "checkpoint of the long run", proc)


@pytest.mark.parametrize("name,send", [
    ("SIGINT", lambda proc: os.killpg(proc.pid, signal.SIGINT)),  # Ctrl-C: the terminal signals the whole group
    ("SIGTERM", lambda proc: proc.send_signal(signal.SIGTERM)),
    ("SIGHUP", lambda proc: proc.send_signal(signal.SIGHUP)),
])
def test_a_stop_signal_stops_the_runs_and_records_what_their_datasets_say(tmp_path, name, send):
    """Before: SIGTERM left the manifest at running and exited 143 (SIGHUP likewise, 129)."""
    out = tmp_path / "out"
    cmd = [str(SPHFLOW), "sweep", str(stop_sweep(tmp_path)), "--out", str(out), "--workers", "1"]
    res = signalled(cmd, out, send, lambda proc: first_run_done_and_second_recording(out, proc))
    check_stopped(res, out, name)


def test_after_sigint_the_next_sweep_keeps_the_completed_run_and_resumes_the_interrupted_one(tmp_path):
    """Before: SIGINT to the sweep (kill -INT) waited for the running runs to end, then marked
    them interrupted although their datasets said completed, and the next sweep ran them again."""
    out = tmp_path / "out"
    cmd = [str(SPHFLOW), "sweep", str(stop_sweep(tmp_path)), "--out", str(out), "--workers", "1"]

    def sigint(proc):
        proc.send_signal(signal.SIGINT)

    check_stopped(signalled(cmd, out, sigint, lambda proc: first_run_done_and_second_recording(out, proc)),
                  out, "SIGINT")
    done, long = list(Manifest.load(out).runs)
    before = (out / "runs" / f"{done}.nc").stat()
    checkpoint = out / "runs" / f"{long}.ckpt.npz"
    saved = checkpoint.stat().st_mtime_ns

    def resumed_and_recording(proc):  # the resumed run has written a checkpoint of its own
        wait_for(lambda: manifest_says(out, "completed", "running"), "the long run running again", proc)
        wait_for(lambda: checkpoint.exists() and checkpoint.stat().st_mtime_ns != saved, "a new checkpoint", proc)

    check_stopped(signalled(cmd, out, sigint, resumed_and_recording), out, "SIGINT")
    now = (out / "runs" / f"{done}.nc").stat()
    assert (now.st_ino, now.st_mtime_ns) == (before.st_ino, before.st_mtime_ns)  # kept, not run again
    assert "--resume" in (out / "logs" / f"{long}.log").read_text().splitlines()[0]


# --- a grid too big to start unasked ---------------------------------------------------------

def test_a_grid_of_more_than_1000_runs_needs_yes_and_is_refused_before_composing_them(tmp_path):
    """Before: the 10,000 runs started at once. The refusal comes before composing each run
    (which takes minutes for 10,000), so this takes seconds."""
    path = sweep_file(tmp_path, TINY + f"grid:\n  fluid.nu: {[0.01 + 1e-5 * i for i in range(100)]}\n"
                                       f"  fluid.c0: {list(range(10, 110))}\n")
    msg = one_error(invoke("sweep", path, "--out", tmp_path / "out"))
    assert "10000 runs" in msg and "more than 1000" in msg and "--yes" in msg
    assert not (tmp_path / "out").exists()


def test_a_sweep_of_more_than_1e10_particle_steps_needs_yes(tmp_path):
    """Three runs of 102,400 particles to t = 10 s: the plan is in the message."""
    path = sweep_file(tmp_path, "set: {discretization.resolution: 320}\ngrid:\n  fluid.nu: [0.05, 0.1, 0.2]\n")
    msg = one_error(invoke("sweep", path, "--out", tmp_path / "out"))
    assert "3 runs" in msg and "particle-steps" in msg and "MiB a run" in msg and "--yes" in msg
    assert not (tmp_path / "out").exists()


def test_a_small_sweep_prints_its_plan_and_runs_without_yes(tmp_path):
    """stretch_tiny: 4 runs of 36 and 64 particles. The plan counts the steps of the largest
    time step, a lower bound: the runs took at least as many right-hand sides."""
    res = invoke("sweep", ROOT / "cases/sweeps/stretch_tiny.yaml", "--out", tmp_path / "out", "--workers", "2")
    assert res.exit_code == 0, res.output
    [line] = [line for line in res.output.splitlines() if line.startswith("plan:")]
    assert line.startswith("plan: 4 runs, at least ") and "MiB a run" in line, line
    planned_rhs = float(line.split(" particle-steps and ")[1].split()[0])
    with netCDF4.Dataset(tmp_path / "out/sweep.nc") as ds:
        assert 0 < planned_rhs <= ds["rhs_evaluations"][:].sum()


# --- a base that is a sweep file -----------------------------------------------------------

def test_a_base_that_is_a_sweep_file_is_named_as_such(tmp_path):
    """Before: eight 'missing key' lines about the case, none naming the cause."""
    inner = sweep_file(tmp_path, TINY + "grid:\n  fluid.nu: [0.05, 0.1]\n", "inner.yaml")
    outer = tmp_path / "outer.yaml"
    outer.write_text(f"base: {inner.name}\ngrid:\n  fluid.c0: [10, 20]\n")
    msg = one_error(invoke("sweep", outer, "--out", tmp_path / "out"))
    assert f"{outer}: key 'base': {inner} is a sweep file, not a case file" in msg, msg
    assert "missing key" not in msg
    assert not (tmp_path / "out").exists()


# --- a manifest of the wrong shape ---------------------------------------------------------

def a_manifest(tmp_path) -> tuple[Path, dict]:
    """A real manifest of a two-run sweep (not run): what each damaged copy starts from."""
    path = sweep_file(tmp_path, TINY + "grid:\n  fluid.nu: [0.05, 0.1]\n")
    sweep = load_sweep(path)
    runs = [{"id": r.id, "index": list(r.index), "values": r.values, "log": f"logs/{r.id}.log", "status": "pending",
             "wall_time_s": None, "message": ""} for r in sweep.runs]
    return path, {"sweep": str(path.resolve()), "axes": [axis.values for axis in sweep.axes], "runs": runs}


def damaged(good: dict, how: str):
    data = json.loads(json.dumps(good))
    if how == "a list":
        return [data]
    if how == "no runs":
        del data["runs"]
    elif how == "axes a number":
        data["axes"] = 3
    elif how == "a run a string":
        data["runs"][0] = "abc"
    elif how == "wall time a string":
        data["runs"][0]["wall_time_s"] = "fast"
    elif how == "values a number":
        data["runs"][1]["values"] = 3
    elif how == "index off the grid":
        data["runs"][1]["index"] = [7]
    elif how == "an unknown field":
        data["runs"][0]["colour"] = "red"
    return data


SHAPES = ["a list", "no runs", "axes a number", "a run a string", "wall time a string", "values a number",
          "index off the grid", "an unknown field"]


@pytest.mark.parametrize("how", SHAPES)
def test_a_manifest_of_the_wrong_shape_is_one_message_naming_it(tmp_path, how):
    """Before: `status` and `report` ended in 'internal error: TypeError/ValueError ...' (exit 1)
    for wrong types; a list gave a message with a raw TypeError in it."""
    sweep, good = a_manifest(tmp_path)
    out = tmp_path / "out"
    out.mkdir()
    manifest = out / "manifest.json"
    text = json.dumps(damaged(good, how))
    manifest.write_text(text)
    for args in (("status", out), ("report", out), ("sweep", sweep, "--out", out)):
        msg = one_error(invoke(*args))
        assert f"{manifest}: damaged, not a sweep manifest" in msg and "delete it" in msg, (args, msg)
        assert "Error:" not in msg, msg  # the reason in words, not an exception's name
    assert manifest.read_text() == text  # left as it was, for the user to look at


def test_the_good_manifest_the_damaged_ones_start_from_loads(tmp_path):
    sweep, good = a_manifest(tmp_path)
    (tmp_path / "manifest.json").write_text(json.dumps(good))
    assert [r.status for r in Manifest.load(tmp_path).runs.values()] == ["pending", "pending"]
