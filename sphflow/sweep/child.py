"""One run of a sweep in a child process: ``python -m sphflow run`` with its output logged, within
a timeout, with the stop signals passed on; how it ended comes back as the outcome record the
child writes (:mod:`sphflow.run.outcome`), not from its log.

Everything here runs in a pool or Dask worker, so it imports little: a timeout or a crash of the
child then fails only that run, and the worker only waits for it.
"""
from __future__ import annotations

import ctypes
import fcntl
import os
import shlex
import signal
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

from ..io.checkpoint import checkpoint_path
from ..errors import BAD_INPUT_STATUS, FAILED, INTERRUPTED, CaseError
from ..run.outcome import OUTCOME_ENV, outcome_path, read_outcome
from ..io.outdir import dataset_lock


TERM_GRACE_S = 10.0  # a run stopped by SIGTERM finishes its dataset within this, or is killed
PASS_ON_SIGNAL = signal.SIGUSR1  # from the sweep to its pool workers: stop your run
_PR_SET_PDEATHSIG = 1
_LIBC = ctypes.CDLL(None) if sys.platform.startswith("linux") else None


@dataclass(frozen=True)
class Job:
    run_id: str
    case_file: str
    runs_dir: str
    log_file: str
    timeout: float | None
    single_thread: bool  # NUMBA_NUM_THREADS=1: other runs share the cores

    @property
    def dataset(self) -> Path:
        return Path(self.runs_dir) / f"{self.run_id}.nc"


@dataclass(frozen=True)
class Ended:
    status: str
    message: str
    wall_time_s: float


def _die_with_parent() -> None:
    """Linux: SIGTERM this process when its parent dies, so a killed sweep stops its pool
    workers and they their runs (a run then finishes its dataset as interrupted)."""
    if _LIBC is not None:
        _LIBC.prctl(_PR_SET_PDEATHSIG, signal.SIGTERM)


class _PassOn:
    """A pool worker's handler of PASS_ON_SIGNAL, what the sweep sends its workers for each stop
    signal it receives: each is passed on, once, as SIGTERM to the `sphflow run` child running
    then (which finishes its dataset as interrupted, and aborts on a second one, as on a second
    Ctrl-C). A signal of its own, so that SIGTERM keeps its default in a worker: the pool ends a
    worker with it, and so does PR_SET_PDEATHSIG when the sweep dies."""

    def __init__(self):
        self.received = 0
        self.passed = 0
        self.child: subprocess.Popen | None = None

    def __call__(self, signum, frame) -> None:
        self.received += 1
        self.pass_on()

    def attach(self, child: subprocess.Popen | None) -> None:
        """Pass the signals to ``child`` (None: no run) from now on, and those that came while
        it started; one that came before execute began stops it starting a run at all."""
        self.child = child
        self.pass_on()

    def pass_on(self) -> None:
        while self.child is not None and self.passed < self.received:
            self.passed += 1
            self.child.send_signal(signal.SIGTERM)


_PASS_ON = _PassOn()


def pool_worker() -> None:
    """Initializer of a local pool worker: it dies with the sweep, and sits in a process group of
    its own with its runs, so that a Ctrl-C at the terminal reaches only the sweep, which
    passes it on once to each worker and they to their run."""
    _die_with_parent()
    os.setpgid(0, 0)
    signal.signal(PASS_ON_SIGNAL, _PASS_ON)


def execute(job: Job) -> Ended:
    """Run one case as ``python -m sphflow run`` with its output logged, within the timeout.

    The log file stays locked while the child lives (the child holds it as stdout), so a
    rerun of a run whose child outlived a killed sweep waits for it instead of writing the
    same files beside it."""
    start = time.perf_counter()
    if _PASS_ON.received:  # a pool worker handed this job as the sweep was being stopped
        return Ended(INTERRUPTED, "the sweep was stopped before this run started", 0.0)
    env = {**os.environ, OUTCOME_ENV: str(outcome_path(job.dataset)),
           **({"NUMBA_NUM_THREADS": "1"} if job.single_thread else {})}
    cmd = [sys.executable, "-m", "sphflow", "run", job.case_file, "--out", job.runs_dir]
    with open(job.log_file, "a") as log:
        fcntl.flock(log, fcntl.LOCK_EX)
        log.truncate(0)
        try:
            cmd += _resume_or_clear(job.dataset)
        except CaseError as exc:  # another process writes this dataset
            return Ended(FAILED, str(exc), time.perf_counter() - start)
        log.write(shlex.join(cmd) + "\n")
        log.flush()
        child = subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=log, stderr=subprocess.STDOUT, env=env,
                                 preexec_fn=_die_with_parent)
        _PASS_ON.attach(child)
        try:
            code = _wait(child, job.timeout)
        finally:
            _PASS_ON.attach(None)
    status, message = _outcome(job, code)
    return Ended(status, message, time.perf_counter() - start)


def _resume_or_clear(dataset: Path) -> list[str]:
    """``["--resume"]`` after an interrupted or killed attempt (it left a checkpoint), else
    the files of the last attempt removed, under the dataset's lock: a `sphflow run` writing
    there keeps its files (CaseError). The child takes the lock again for its whole run."""
    part = dataset.with_name(dataset.name + ".part")
    with dataset_lock(dataset):
        outcome_path(dataset).unlink(missing_ok=True)  # the last attempt's: this one writes its own
        if checkpoint_path(dataset).exists() and (dataset.exists() or part.exists()):
            return ["--resume"]
        for leftover in (dataset, part):
            leftover.unlink(missing_ok=True)
        return []


def _wait(child: subprocess.Popen, timeout: float | None) -> int | None:
    """The child's exit code, or None if it ran over ``timeout``: then SIGTERM lets it finish
    its dataset as interrupted, and SIGKILL follows if it does not within TERM_GRACE_S."""
    try:
        return child.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        child.terminate()
        try:
            child.wait(timeout=TERM_GRACE_S)
        except subprocess.TimeoutExpired:
            child.kill()
            child.wait()
        return None


def _outcome(job: Job, code: int | None) -> tuple[str, str]:
    """(status, message) of the run from the outcome record its child wrote (sphflow.run.outcome);
    without one that matches its exit code, the child was killed or did not get to its end."""
    if code is None:
        return FAILED, f"timed out after {job.timeout:g} s"
    record = read_outcome(outcome_path(job.dataset))
    if record is None or record.exit_code != code:
        return FAILED, _without_record(code)
    if record.status == BAD_INPUT_STATUS:
        return FAILED, f"sphflow run exited with status {code}; see the log: {record.message}"
    return record.status, record.message


def _without_record(code: int) -> str:
    if code < 0:
        return f"sphflow run was killed by {signal.Signals(-code).name} before it recorded an outcome; see the log"
    return f"sphflow run exited with status {code} without recording an outcome; see the log"
