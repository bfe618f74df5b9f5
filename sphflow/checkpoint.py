"""Checkpoints: the full state at an output time, so an interrupted run resumes exactly.

Written at every frame, before the frame itself, through a temporary file and a rename, so a
crash at any moment leaves either the previous checkpoint or the new one, never half of one.
A run resumed from it repeats that frame and goes on bit for bit as if never stopped: the
state is kept in its in-memory particle order and the neighbour list is rebuilt at every frame
in both runs (the pair loop is a gather with no reductions, so the thread count does not matter).
"""
from __future__ import annotations

import os
import tempfile
from dataclasses import dataclass, fields
from pathlib import Path

import numpy as np


@dataclass
class Checkpoint:
    t: float
    steps: int
    next_target: int  # index k of the next output time k * output.every
    frame_index: int  # index of the frame written at t
    rhs_evaluations: int
    wall_time_s: float  # of the run so far, so a resumed run reports its whole cost
    dt0: float
    x0_box: np.ndarray  # (2, dim): corners of the initial particle cloud, for the extent check
    x: np.ndarray
    v: np.ndarray
    rho: np.ndarray
    m: np.ndarray
    pid: np.ndarray
    case_yaml: str

    def save(self, path: Path) -> None:
        path = Path(path)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.name, suffix=".tmp")
        with os.fdopen(fd, "wb") as fh:
            np.savez(fh, **{f.name: np.asarray(getattr(self, f.name)) for f in fields(self)})
        os.replace(tmp, path)

    @classmethod
    def load(cls, path: Path) -> "Checkpoint":
        with np.load(path, allow_pickle=False) as data:
            values = {f.name: data[f.name] for f in fields(cls)}
        scalars = {"t": float, "steps": int, "next_target": int, "frame_index": int, "rhs_evaluations": int,
                   "wall_time_s": float, "dt0": float, "case_yaml": str}
        return cls(**{k: (scalars[k](v) if k in scalars else v) for k, v in values.items()})


def checkpoint_path(dataset: Path) -> Path:
    """``<out>/<name>.nc`` -> ``<out>/<name>.ckpt.npz``."""
    return dataset.with_name(dataset.name.removesuffix(".nc") + ".ckpt.npz")
