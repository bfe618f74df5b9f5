"""How a command ends: bad input (:class:`CaseError`), the statuses a run ends with, and the exit
code of each, in one place for the CLI, the run, the sweep (whose child runs' outcome records
name these statuses) and the signal handling. Imports nothing, so it is cheap to load first.
"""
from __future__ import annotations


class CaseError(ValueError):
    """Bad input: the CLI prints the message and exits with status 2."""


# The statuses a run ends with (its dataset's `status` attribute, its progress file, the sweep's manifest).
COMPLETED, FAILED, DIVERGED, IO_FAILED, INTERRUPTED = "completed", "failed", "diverged", "io_error", "interrupted"
ENDINGS = (COMPLETED, FAILED, DIVERGED, INTERRUPTED, IO_FAILED)
FINISHED = (COMPLETED, DIVERGED)  # a run that ended so is not resumed: a rerun would only repeat it
PENDING, RUNNING = "pending", "running"  # a run of a sweep before it ends (a dataset is "running" while written)
SWEEP_STATUSES = (PENDING, RUNNING, *ENDINGS)  # what a sweep's manifest records

BAD_INPUT_STATUS = "bad input"  # a run refused before it started (its outcome record, not a dataset's status)

# The exit code of each ending of `sphflow run` (and, for bad input, of every command).
EXIT = {COMPLETED: 0, FAILED: 1, BAD_INPUT_STATUS: 2, DIVERGED: 3, IO_FAILED: 4, INTERRUPTED: 130}
INTERNAL_ERROR = EXIT[FAILED]  # a bug in sphflow or a plugin: one line, the traceback only on request
BAD_INPUT = EXIT[BAD_INPUT_STATUS]
IO_ERROR = EXIT[IO_FAILED]  # an output could not be written (a full disk, an I/O error)
INTERRUPTED_EXIT = EXIT[INTERRUPTED]  # a stop signal (SIGINT, SIGTERM, SIGHUP)
SHOW_TRACEBACK = "SPHFLOW_TRACEBACK"  # set to 1 for the traceback of an internal error (the CLI, a run)


def sweep_exit_code(statuses: set[str]) -> int:
    """`sphflow sweep`'s exit code from its runs' statuses: 1 if any failed or was interrupted
    (run it again), else 4 if any could not write its output, else 3 if any diverged, else 0."""
    if statuses & {FAILED, INTERRUPTED}:
        return EXIT[FAILED]
    if IO_FAILED in statuses:
        return EXIT[IO_FAILED]
    return EXIT[DIVERGED] if DIVERGED in statuses else EXIT[COMPLETED]
