"""Atomic writes: every file sphflow replaces is written whole under a temporary name and renamed.

A reader, or a process killed mid-write, sees the old file or the new one, never half of one;
the fsync of the file before the rename and of its folder after it make that hold across a power
loss as well. The temporaries are ``<name>.<random>.tmp`` in the file's own folder (a rename does
not cross file systems), so ``<name>*.tmp`` finds those a killed writer left. Standard library
only: the run's progress file and the child's outcome record use it without slow imports.
"""
from __future__ import annotations

import os
import tempfile
from contextlib import contextmanager
from pathlib import Path
from typing import IO, Iterator


@contextmanager
def replacing(path: Path, mode: str = "wb") -> Iterator[IO]:
    """A file open on a temporary beside ``path``; when the body ends without error it is synced
    and renamed to ``path``, else removed (``path`` keeps what it held)."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f"{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, mode) as fh:
            yield fh
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    sync_folder(path.parent)


def write_atomic(path: Path, data: str | bytes) -> None:
    """Replace ``path`` by ``data`` (text or bytes) atomically."""
    with replacing(path, "wb" if isinstance(data, bytes) else "w") as fh:
        fh.write(data)


def move_into_place(source: Path, path: Path) -> Path:
    """Rename a file written whole under another name (a finished ``.part``) to ``path``, its
    contents synced first and the rename after; returns ``path``."""
    with open(source, "rb") as fh:
        os.fsync(fh.fileno())
    os.replace(source, path)
    sync_folder(Path(path).parent)
    return Path(path)


def sync_folder(folder: Path) -> None:
    """fsync a folder, so the renames in it survive a power loss."""
    fd = os.open(folder, os.O_RDONLY | os.O_DIRECTORY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)
