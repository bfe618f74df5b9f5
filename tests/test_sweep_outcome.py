"""A sweep's child run reports how it ended as data (sphflow.run.outcome), not through its log: the
child writes a record beside its dataset, the parent reads it, and a child that left none
(killed) is said to be so from its exit code."""
import json
import os
import signal
import subprocess
import time
from pathlib import Path

import pytest
import yaml

from sphflow.errors import EXIT
from sphflow.run.outcome import OUTCOME_ENV, outcome_path, read_outcome
from sphflow.sweep.child import Job, _outcome, execute
from support import SPHFLOW, frames_written

ROOT = Path(__file__).resolve().parents[1]


def case_file(folder: Path, name: str, **settings) -> Path:
    """cases/stretch.yaml at resolution 6, named ``name``, with dotted ``settings`` (a__b for a.b)."""
    case = yaml.safe_load((ROOT / "cases/stretch.yaml").read_text())
    case["name"] = name
    for key, value in {"discretization__resolution": 6, "time__t_end": 0.02, **settings}.items():
        section, field = key.split("__")
        case[section][field] = value
    path = folder / f"{name}.yaml"
    path.write_text(yaml.safe_dump(case))
    return path


def job(folder: Path, name: str, case: Path | None = None) -> Job:
    return Job(name, str(case or folder / f"{name}.yaml"), str(folder), str(folder / f"{name}.log"), None, True)


@pytest.mark.parametrize("name,settings,status,exit_code", [
    ("done", {}, "completed", 0),
    ("blown", {"fluid__c0": 0.5, "time__cfl": 2.0}, "diverged", 3),  # diverges in its first step
    ("refused", {"fluid__nu": -1.0}, "bad input", 2),
])
def test_the_child_writes_its_outcome_and_the_sweep_records_it(tmp_path, name, settings, status, exit_code):
    ended = execute(job(tmp_path, name, case_file(tmp_path, name, **settings)))
    record = json.loads(outcome_path(tmp_path / f"{name}.nc").read_text())
    assert record["status"] == status and record["exit_code"] == exit_code
    if status == "bad input":  # refused before it ran: no time, no steps; the sweep fails the run, saying why
        assert record["t"] is None and record["steps"] is None and "greater than or equal to 0" in record["message"]
        assert ended.status == "failed" and record["message"] in ended.message
    else:
        assert record["steps"] > 0 and 0 < record["t"] <= 0.02
        assert (ended.status, ended.message) == (status, record["message"])
    if status == "diverged":
        assert "density" in record["message"]


def test_an_interrupted_child_records_where_it_stopped(tmp_path):
    """SIGTERM once the run has written a frame: it ends as interrupted, exit 130, with its t."""
    dataset = tmp_path / "stopped.nc"
    record_path = outcome_path(dataset)
    case = case_file(tmp_path, "stopped", time__t_end=1000.0, output__every=0.005)
    proc = subprocess.Popen([str(SPHFLOW), "run", str(case), "--out", str(tmp_path)], stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, env={**os.environ, OUTCOME_ENV: str(record_path)})
    deadline = time.time() + 300
    while frames_written(dataset) < 2 and time.time() < deadline and proc.poll() is None:
        time.sleep(0.05)
    proc.send_signal(signal.SIGTERM)
    assert proc.wait(timeout=120) == EXIT["interrupted"]
    record = read_outcome(record_path)
    assert record.status == "interrupted" and record.exit_code == 130 and record.t > 0 and record.steps > 0


def write_record(folder: Path, name: str, **record) -> Job:
    outcome_path(folder / f"{name}.nc").write_text(json.dumps(record))
    (folder / f"{name}.log").write_text("error: what the log says, which the sweep no longer reads\n")
    return job(folder, name)


def test_the_sweep_reads_the_record_not_the_log(tmp_path):
    refused = write_record(tmp_path, "refused", status="bad input", message="fluid.nu: must be >= 0", exit_code=2,
                           t=None, steps=None)
    assert _outcome(refused, 2) == ("failed", "sphflow run exited with status 2; see the log: fluid.nu: must be >= 0")
    diverged = write_record(tmp_path, "diverged", status="diverged", message="density left its band", exit_code=3,
                            t=0.1, steps=7)
    assert _outcome(diverged, 3) == ("diverged", "density left its band")


def test_a_child_that_left_no_record_is_said_to_be_killed_or_cut_short(tmp_path):
    """No record (SIGKILL, or a crash before the end), or one that its exit code belies (a stale
    file of another attempt): the run failed, and the message says how the child ended."""
    killed = job(tmp_path, "killed")
    assert _outcome(killed, -signal.SIGKILL) == (
        "failed", "sphflow run was killed by SIGKILL before it recorded an outcome; see the log")
    assert _outcome(killed, 1) == (
        "failed", "sphflow run exited with status 1 without recording an outcome; see the log")
    stale = write_record(tmp_path, "stale", status="completed", message="", exit_code=0, t=1.0, steps=3)
    assert _outcome(stale, -signal.SIGKILL)[1].startswith("sphflow run was killed by SIGKILL")
