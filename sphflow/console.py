"""Terminal output shared by the CLI modules, and how bad input reaches the user."""
from __future__ import annotations

from contextlib import contextmanager

import typer
from rich.console import Console
from rich.markup import escape

from .config import CaseError

BAD_INPUT = 2

out = Console()
err = Console(stderr=True)


def fail(message: str) -> None:
    """One message on stderr and exit status 2: what every user mistake ends in."""
    err.print(f"[bold red]error:[/] {escape(message)}", highlight=False, soft_wrap=True)
    raise typer.Exit(BAD_INPUT)


@contextmanager
def bad_input():
    """A CaseError raised inside becomes :func:`fail`, without a traceback."""
    try:
        yield
    except CaseError as exc:
        fail(str(exc))
