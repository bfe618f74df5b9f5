"""Where a run stands, in ``OUT/<name>.progress.json`` beside its dataset.

A reader never opens the netCDF file a run is writing (HDF5 may see it mid-write); it reads this
small file instead, which the run replaces atomically (temporary file, fsync, rename) after every
frame it has synced and once more when the dataset is finished, with the final status. Fields:
``status`` (running, then the dataset's own final status), ``t``, ``t_end``, ``step``, ``frames``
(frames in the dataset), ``dataset`` (the file holding them), ``pid`` and ``updated`` (Unix time).
"""
from __future__ import annotations

import fcntl
import json
import os
import time
from pathlib import Path

from ..io.atomic import replacing
from ..errors import RUNNING

SUFFIX = ".progress.json"


def progress_path(dataset: Path) -> Path:
    """OUT/<name>.progress.json for the dataset OUT/<name>.nc (or its .part)."""
    name = dataset.name.removesuffix(".part").removesuffix(".nc")
    return dataset.with_name(name + SUFFIX)


class ProgressFile:
    """The progress file of one run; ``write`` replaces it atomically."""

    def __init__(self, dataset: Path, t_end: float):
        self.path, self.t_end = progress_path(dataset), float(t_end)

    def write(self, status: str, t: float, step: int, frames: int, dataset: Path) -> None:
        record = {"status": status, "t": float(t), "t_end": self.t_end, "step": int(step), "frames": int(frames),
                  "dataset": str(dataset), "pid": os.getpid(), "updated": time.time()}
        with replacing(self.path, "w") as fh:
            json.dump(record, fh)


def read_progress(path: Path) -> dict:
    """The record of a progress file (ValueError if it is not one)."""
    try:
        record = json.loads(path.read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise ValueError(f"{path}: not a readable progress file ({exc.__class__.__name__})") from None
    if not isinstance(record, dict) or not {"status", "t", "t_end", "step", "frames"} <= record.keys():
        raise ValueError(f"{path}: not a sphflow progress file")
    return record


def writer_alive(dataset: Path) -> bool:
    """Whether a run holds the dataset's lock now (outdir.dataset_lock: <dataset>.lock, flock)."""
    lock = dataset.with_name(dataset.name.removesuffix(".part") + ".lock")
    try:
        fd = os.open(lock, os.O_RDONLY)
    except OSError:
        return False  # removed on release
    try:
        fcntl.flock(fd, fcntl.LOCK_SH | fcntl.LOCK_NB)
    except OSError:
        return True
    else:
        fcntl.flock(fd, fcntl.LOCK_UN)
        return False
    finally:
        os.close(fd)


def describe(record: dict, alive: bool) -> str:
    """One line: where the run stands."""
    share = f" ({100.0 * record['t'] / record['t_end']:.0f}%)" if record["t_end"] > 0 else ""
    line = (f"{record['status']}: t = {record['t']:.6g} / {record['t_end']:.6g} s{share}, step {record['step']}, "
            f"{record['frames']} frame{'s' * (record['frames'] != 1)} in {record.get('dataset', '?')}")
    if record["status"] == RUNNING and not alive:
        line += "; no run holds its lock: it stopped without finishing (killed?), continue it with --resume"
    return line
