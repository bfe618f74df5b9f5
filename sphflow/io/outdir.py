"""Where a run writes: a usable output folder, one writer per dataset, room for the next frame.

Bad output folders are refused before any work, as bad input (``CaseError``, exit 2). A write
that fails during the run (a full disk, an I/O error) is an :class:`OutputFailed`: the run
stops there with status ``io_error`` and keeps what it wrote before.
"""
from __future__ import annotations

import errno
import fcntl
import os
import time
from contextlib import contextmanager
from pathlib import Path
from typing import Iterator

from ..errors import CaseError

# Free space a frame needs beyond its raw data: netCDF/HDF5 metadata, chunk indexes, the
# final attributes; the files here grow by a few KiB of metadata per frame.
SLACK_BYTES = 64 * 1024


class OutputFailed(Exception):
    """A write the run could not do: ``what`` names the file, ``reason`` the OS's word, and
    ``frame`` / ``t`` the frame it was for (set by the caller that knows it)."""

    def __init__(self, what: Path, reason: str, frame: int = 0, t: float = 0.0):
        super().__init__(f"{what}: {reason}")
        self.what, self.reason, self.frame, self.t = what, reason, frame, t


def usable_folder(out: Path) -> Path:
    """``out``, created if needed; CaseError if it is a file, a dangling link or a link loop, has
    a name too long for the file system, or cannot be made or written."""
    out = Path(out)
    _refuse_long_names(out)
    _refuse_broken_links(out)
    if os.path.exists(out) and not os.path.isdir(out):  # os.path: Path.exists raises for some names
        raise CaseError(f"--out {out}: is a file, not a folder; name a folder for the run's dataset")
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise CaseError(f"--out {out}: cannot create the folder ({exc.strerror}); name another folder") from None
    return out


def _refuse_long_names(out: Path) -> None:
    """CaseError for a component of ``out`` longer than its file system's NAME_MAX (the OS would
    refuse it with ENAMETOOLONG at the first file written, or in ``exists()`` already)."""
    existing = next((p for p in out.absolute().parents if os.path.isdir(p)), Path("/"))
    limit = os.pathconf(existing, "PC_NAME_MAX")
    for part in out.parts:
        if len(os.fsencode(part)) > limit:
            raise CaseError(f"--out {out}: the name '{part[:20]}...' has {len(os.fsencode(part))} bytes, more than "
                            f"the {limit} the file system allows for one name; name a folder with a shorter name")


def _refuse_broken_links(out: Path) -> None:
    """CaseError if ``out`` or a folder above it is a symbolic link that leads nowhere: dangling, or a loop."""
    for path in (out, *out.parents):
        if os.path.islink(path) and not os.path.exists(path):
            target = os.path.join(path.parent, os.readlink(path))  # a relative link is relative to its folder
            try:
                os.stat(path)
            except OSError as exc:
                if exc.errno == errno.ELOOP:
                    raise CaseError(f"--out {out}: {path} is a symbolic link loop (it points to {target}, which "
                                    "leads back to it); name a real folder") from None
            raise CaseError(f"--out {out}: {path} is a dangling symbolic link to {target}, which does not exist; "
                            f"create {target}, or name another folder")


def refuse_folders(paths: list[Path]) -> None:
    """CaseError if a file the run writes (its dataset, checkpoint, lock) has a folder in its place:
    found before any work, not when the finished dataset cannot be renamed into it."""
    for path in paths:
        if path.is_dir():
            raise CaseError(f"{path}: is a folder, and the run writes a file of that name; move the folder away "
                            "or give the run another --out")


@contextmanager
def dataset_lock(dataset: Path) -> Iterator[Path]:
    """Hold an exclusive OS lock on ``<dataset>.lock`` while the body runs; yields its path.

    flock, not a marker file: the lock dies with its process, so a killed run never blocks
    the next one. The file keeps the holder's PID for the message a second writer gets, and
    is removed on release (a killed holder leaves it, to be reused)."""
    lock = lock_path(dataset)
    fd = _locked(lock, dataset)
    try:
        try:
            os.ftruncate(fd, 0)
            os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
        except OSError as exc:
            raise CaseError(f"--out {dataset.parent}: cannot write there ({exc.strerror}); "
                            "name a folder you can write to") from None
        yield lock
    finally:
        lock.unlink(missing_ok=True)  # still locked, also after bad input: a process that opened it finds it stale
        os.close(fd)  # releases the lock


def lock_path(dataset: Path) -> Path:
    return dataset.with_name(dataset.name + ".lock")


def _locked(lock: Path, dataset: Path) -> int:
    """An fd holding the flock of the file now at ``lock`` (retried if it was removed meanwhile)."""
    while True:
        try:
            fd = os.open(lock, os.O_RDWR | os.O_CREAT, 0o644)
        except OSError as exc:
            raise CaseError(f"--out {dataset.parent}: cannot write there ({exc.strerror}); "
                            "name a folder you can write to") from None
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = _holder(fd)
            os.close(fd)
            raise CaseError(f"{dataset}: another run is writing this dataset (process {holder} holds {lock}); "
                            "wait for it to end, or give this run another --out") from None
        try:
            if os.stat(lock).st_ino == os.fstat(fd).st_ino:
                return fd
        except FileNotFoundError:
            pass
        os.close(fd)  # the holder released and removed it between our open and flock


def _holder(fd: int) -> str:
    """The PID the lock holder wrote (it may be a moment behind taking the lock)."""
    for _ in range(20):
        pid = os.pread(fd, 32, 0).decode(errors="replace").strip()
        if pid:
            return pid
        time.sleep(0.01)
    return "unknown"


def ensure_room(folder: Path, needed: int, what: Path, frame: int, t: float) -> None:
    """OutputFailed unless ``folder``'s file system has ``needed`` bytes (plus SLACK_BYTES) free.

    Checked before each frame, so a filling disk stops the run between frames, with every
    file consistent, rather than inside a netCDF write."""
    free = free_bytes(folder)
    if free < needed + SLACK_BYTES:
        raise OutputFailed(what, f"{os.strerror(errno.ENOSPC)} ({free / 1024:.0f} KiB free, "
                                 f"{(needed + SLACK_BYTES) / 1024:.0f} KiB needed)", frame, t)


def free_bytes(folder: Path) -> int:
    """Bytes an unprivileged process may still write on ``folder``'s file system."""
    st = os.statvfs(folder)
    return st.f_bavail * st.f_frsize
