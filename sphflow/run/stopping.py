"""Stopping a run on a signal: SIGINT, SIGTERM and SIGHUP all ask it to stop (exit 130, interrupted).

Standard library only, so the console script installs the handlers before its slow imports.
Two modes. *At once* (the console script's start-up, which writes nothing): a signal raises
:class:`Interrupted` where the process is. *Cooperative* (``sphflow run``): the first signal only
sets the flag, which the run polls between its set-up stages and between right-hand-side
evaluations, so it ends with its dataset (if one was started) finished as interrupted and its lock
released; a second signal raises at once.
"""
from __future__ import annotations

import signal
import sys
from contextlib import contextmanager

from ..errors import INTERRUPTED_EXIT

SIGNALS = tuple(getattr(signal, name) for name in ("SIGINT", "SIGTERM", "SIGHUP") if hasattr(signal, name))


class Interrupted(KeyboardInterrupt):
    """A stop signal honoured where the process was (start-up, set-up, or a second signal)."""


def stop_if_asked(should_stop, where: str) -> None:
    """Raise :class:`Interrupted` if a stop was asked (a poll between pieces of set-up work)."""
    if should_stop():
        raise Interrupted(f"stopped on request {where}, before the run started; no dataset was written")


class StopFlag:
    """Set by a stop signal; calling it tells whether one came."""

    def __init__(self, at_once: bool = False):
        self.signum: int | None = None
        self._at_once = at_once

    def __call__(self) -> bool:
        return self.signum is not None

    def handle(self, signum, frame) -> None:
        first = self.signum is None
        if first:
            self.signum = signum
        if self._at_once or not first:
            raise Interrupted(f"{signal.Signals(signum).name} received")


def install(flag: StopFlag) -> dict:
    """``flag`` handles every stop signal; returns the handlers it replaced."""
    return {s: signal.signal(s, flag.handle) for s in SIGNALS}


@contextmanager
def stop_on_signals():
    """A cooperative StopFlag for the duration; the previous handlers come back after it."""
    flag = StopFlag()
    previous = install(flag)
    try:
        yield flag
    finally:
        for s, h in previous.items():
            signal.signal(s, h)


def main() -> None:
    """The console script: stop signals raise Interrupted (exit 130) from the first line on,
    through the imports, until a command installs its own handling."""
    install(StopFlag(at_once=True))
    try:
        from ..cli.app import main as cli_main
    except Interrupted as exc:
        sys.stderr.write(f"interrupted: {exc} during start-up; nothing was written\n")
        raise SystemExit(INTERRUPTED_EXIT) from None
    cli_main()
