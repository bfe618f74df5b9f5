"""The outcome record a `sphflow run` leaves for the process that started it.

A sweep starts each run as a child process and needs to know how it ended: its status, the
message, how far it got. The child writes that as data, not as a line the parent would fish
out of its log: when the environment names a file in ``SPHFLOW_OUTCOME``, `sphflow run`
replaces it atomically, once, as it ends, with ``{"status", "message", "exit_code", "t",
"steps"}`` (``t`` and ``steps`` null if the run never started stepping). ``status`` is one of
:data:`sphflow.errors.ENDINGS`, or ``"bad input"`` for a refused case or output folder. A child
that leaves no record did not get to its end (it was killed): the parent says so from its exit
code. The log stays for people to read. Standard library only: written on every way out of
`sphflow run`, including its start-up.
"""
from __future__ import annotations

import json
import os
from dataclasses import asdict, dataclass
from pathlib import Path

from ..io.atomic import write_atomic
from ..errors import BAD_INPUT_STATUS, EXIT, FAILED, INTERRUPTED, CaseError

OUTCOME_ENV = "SPHFLOW_OUTCOME"  # the file the parent asks the child to write its outcome to


@dataclass(frozen=True)
class RunOutcome:
    status: str  # an ending of errors.ENDINGS, or errors.BAD_INPUT_STATUS
    message: str
    exit_code: int  # what the child exits with: errors.EXIT of the status
    t: float | None = None  # simulated time reached
    steps: int | None = None


class OutcomeRecorder:
    """Records how `sphflow run` ends, once: :meth:`record` for the endings the command handles
    itself; leaving the ``with`` block on an exception nothing recorded yet records it as bad
    input (CaseError), interrupted (a stop signal raising at once) or an internal error."""

    def __init__(self):
        self.recorded = False

    def record(self, status: str, message: str, t: float | None = None, steps: int | None = None) -> None:
        path = os.environ.get(OUTCOME_ENV)
        if path and not self.recorded:
            try:
                write_atomic(Path(path), json.dumps(asdict(RunOutcome(status, message, EXIT[status], t, steps))))
            except OSError:
                pass  # a full disk: the parent finds no record and goes by the exit code
        self.recorded = True

    def __enter__(self) -> OutcomeRecorder:
        return self

    def __exit__(self, kind, exc, traceback) -> None:
        if exc is None or self.recorded:
            return
        if isinstance(exc, CaseError):
            self.record(BAD_INPUT_STATUS, str(exc))
        elif isinstance(exc, KeyboardInterrupt):
            self.record(INTERRUPTED, str(exc) or "interrupted")
        elif isinstance(exc, Exception):
            self.record(FAILED, f"internal error: {type(exc).__name__}: {exc}")


def read_outcome(path: Path) -> RunOutcome | None:
    """The record at ``path``; None if there is none or not one of these (a killed child left none)."""
    try:
        record = RunOutcome(**json.loads(Path(path).read_text()))
    except (OSError, ValueError, TypeError):
        return None
    return record if EXIT.get(record.status) == record.exit_code else None


def outcome_path(dataset: Path) -> Path:
    """``runs/<id>.outcome.json`` beside the dataset ``runs/<id>.nc`` of a sweep's run."""
    return dataset.with_name(dataset.name.removesuffix(".nc") + ".outcome.json")
