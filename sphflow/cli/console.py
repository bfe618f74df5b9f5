"""Terminal output shared by the CLI modules, and how bad input reaches the user."""
from __future__ import annotations

from contextlib import contextmanager

import typer
from rich.console import Console
from rich.markup import escape

from ..errors import BAD_INPUT, INTERNAL_ERROR, IO_ERROR, SHOW_TRACEBACK, CaseError

out = Console()
err = Console(stderr=True)


def fail(message: str) -> None:
    """One message on stderr and exit status 2: what every user mistake ends in."""
    err.print(f"[bold red]error:[/] {escape(message)}", highlight=False, soft_wrap=True)
    raise typer.Exit(BAD_INPUT)


def internal_error(exc: Exception) -> int:
    """One line for an exception nothing expected; what was written stays (files are renamed
    into place only when complete). Returns the exit status."""
    err.print(f"[bold red]internal error:[/] {escape(f'{type(exc).__name__}: {exc}')} (a bug in sphflow or a "
              f"plugin; {SHOW_TRACEBACK}=1 shows the traceback)", highlight=False, soft_wrap=True)
    return INTERNAL_ERROR


def output_failed(exc: OSError) -> None:
    """A write sphflow could not do (a full disk): one message naming the file, exit IO_ERROR."""
    where = f"{exc.filename}: " if exc.filename else ""
    err.print(f"[bold red]error:[/] {escape(where + (exc.strerror or str(exc)))}; what was written before is "
              "kept: free space, then run the same command again to go on", highlight=False, soft_wrap=True)
    raise typer.Exit(IO_ERROR)


@contextmanager
def bad_input():
    """A CaseError raised inside becomes :func:`fail`, without a traceback."""
    try:
        yield
    except CaseError as exc:
        fail(str(exc))
