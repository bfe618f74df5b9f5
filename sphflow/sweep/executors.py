"""Running a sweep: the runs not yet finished on a local process pool or on Dask, each recorded in
the manifest as it ends, the stop signals passed on to the runs in flight, then ``sweep.nc``.
"""
from __future__ import annotations

import fcntl
import multiprocessing
import os
import signal
import threading
from collections import Counter, deque
from concurrent.futures import FIRST_COMPLETED, Executor, ProcessPoolExecutor, wait
from contextlib import contextmanager
from dataclasses import asdict
from pathlib import Path
from typing import Callable, Iterator

from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn

from ..errors import FAILED, FINISHED, INTERRUPTED, CaseError
from ..io.outdir import usable_folder
from .child import PASS_ON_SIGNAL, Job, execute, pool_worker
from .combine import combine
from .manifest import Manifest, dataset_status, prepare
from .spec import Run, Sweep


STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)  # end a sweep, its runs finishing as interrupted


class SweepInterrupted(Exception):
    """A stop signal ended the sweep; the manifest holds what each stopped run's dataset says."""

    def __init__(self, signum: int, tally: str = ""):
        self.signum = signum
        super().__init__(f"the sweep was stopped by {signal.Signals(signum).name}" + (f" ({tally})" if tally else "")
                         + "; run the same command again to resume the interrupted runs and run the pending ones")


class _Stop:
    """The sweep's handler of the stop signals. While runs are in flight on the local pool, each
    signal is passed on to the pool workers (as PASS_ON_SIGNAL), which pass it to their run, and
    the sweep starts no new run and waits for those to end (a second signal aborts them, as it
    aborts `sphflow run`); anywhere else the first one raises SweepInterrupted."""

    def __init__(self):
        self.signum: int | None = None
        self.workers: Callable[[], list] | None = None  # the processes to forward to

    def __call__(self, signum, frame) -> None:
        self.signum = signum
        if self.workers is None:
            raise SweepInterrupted(signum)
        for worker in self.workers():
            try:
                os.kill(worker.pid, PASS_ON_SIGNAL)
            except ProcessLookupError:  # it exited just now
                pass


@contextmanager
def _stop_on_signals() -> Iterator[_Stop]:
    stop = _Stop()
    if threading.current_thread() is not threading.main_thread():  # signals reach the main thread only
        yield stop
        return
    previous = {signum: signal.signal(signum, stop) for signum in STOP_SIGNALS}
    try:
        yield stop
    finally:
        for signum, handler in previous.items():
            signal.signal(signum, handler)


def run_sweep(sweep: Sweep, out_dir: str | Path, workers: int | None = None, scheduler: str | None = None,
              dask_local: int | None = None, timeout: float | None = None, progress: bool = False) -> Manifest:
    """Run the runs of ``sweep`` not yet finished in ``out_dir``, then write its sweep.nc.

    A run whose manifest status and dataset both say completed (or diverged: a rerun would
    only diverge again) is skipped; failed, interrupted, pending and running ones run again
    (an interrupted one resumes from its checkpoint).
    Runs go to a local pool of ``workers`` processes (default: one per core), to the Dask
    scheduler at ``scheduler``, or to a LocalCluster of ``dask_local`` workers started here.
    A run over ``timeout`` seconds is stopped and marked failed. SIGINT, SIGTERM or SIGHUP
    stops the runs in flight, records each as its dataset ends, and raises SweepInterrupted."""
    _check_options(workers, scheduler, dask_local, timeout)
    out = Path(out_dir).resolve()
    manifest = None
    with _folder_lock(out), _stop_on_signals() as stop:
        try:
            manifest = prepare(sweep, out)
            todo = [run for run in sweep.runs if manifest.runs[run.id].status == "pending"]
            if todo:
                _warm_up(todo)
                _run_all(manifest, todo, timeout, workers, scheduler, dask_local, progress, stop)
            combine(out)
        except SweepInterrupted:  # raised by the handler outside the runs: nothing is left running
            pass
    if stop.signum is not None:
        raise SweepInterrupted(stop.signum, manifest.tally() if manifest else "")
    return manifest


def _run_all(manifest: Manifest, todo: list[Run], timeout: float | None, workers: int | None,
             scheduler: str | None, dask_local: int | None, progress: bool, stop: _Stop) -> None:
    """Run ``todo`` on the pool or Dask cluster, with the stop signals forwarded to the local pool."""
    out = manifest.path.parent
    pool_size = min(workers or os.cpu_count() or 1, len(todo))
    local = scheduler is None and dask_local is None
    with _executor(pool_size, scheduler, dask_local) as (executor, slots), _progress(len(todo), progress) as advance:
        single = min(slots, len(todo)) > 1
        jobs = [_job(out, run, timeout, single) for run in todo]
        stop.workers = multiprocessing.active_children if local else None
        try:
            _drive(manifest, jobs, executor, slots, advance, stop)
        finally:
            stop.workers = None


def _check_options(workers, scheduler, dask_local, timeout) -> None:
    if scheduler is not None and dask_local is not None:
        raise CaseError("--scheduler and --dask-local exclude each other: use one Dask cluster")
    if workers is not None and (scheduler is not None or dask_local is not None):
        raise CaseError("--workers sizes the local pool; a Dask cluster runs one run per worker thread")
    for name, value in (("--workers", workers), ("--dask-local", dask_local), ("--timeout", timeout)):
        if value is not None and value <= 0:
            raise CaseError(f"{name} must be positive (got {value})")


def _loop_key(model) -> tuple:
    """What the generated pair loop of a model depends on (codegen.LoopSpec), plus its forces."""
    return (model.scheme().loop_spec(model.dim), tuple(force.name for force in model.forces))


def _warm_up(runs: list[Run]) -> None:
    """Compile (or load) each distinct pair loop once, here, so the runs load it from numba's
    disk cache instead of compiling the same code side by side."""
    from ..run.simulation import warm_up  # imports numba: only when runs are about to start

    models = {}
    for run in runs:
        models.setdefault(_loop_key(run.model), run.model)
    for model in models.values():
        warm_up(model)


def _job(out: Path, run: Run, timeout: float | None, single_thread: bool) -> Job:
    return Job(run.id, str(out / "cases" / f"{run.id}.yaml"), str(out / "runs"),
               str(out / "logs" / f"{run.id}.log"), timeout, single_thread)


@contextmanager
def _executor(workers: int, scheduler: str | None, dask_local: int | None) -> Iterator[tuple[Executor, int]]:
    """Where runs go and how many may run at once."""
    if scheduler is None and dask_local is None:
        # spawn: numba's threading layer and fork do not mix
        pool = ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn"),
                                   initializer=pool_worker)
        try:
            yield pool, workers
        finally:
            pool.shutdown(wait=False, cancel_futures=True)
        return
    with _dask_client(scheduler, dask_local) as client:
        yield client.get_executor(pure=False), max(1, sum(client.nthreads().values()))


@contextmanager
def _dask_client(scheduler: str | None, dask_local: int | None):
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        raise CaseError("--scheduler and --dask-local need dask.distributed: pip install distributed") from None
    if scheduler is not None:
        try:
            client = Client(scheduler)
        except OSError as exc:
            raise CaseError(f"--scheduler {scheduler}: cannot connect ({exc})") from None
        with client:
            yield client
        return
    with LocalCluster(n_workers=dask_local, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address=None) as cluster, Client(cluster) as client:
        yield client


@contextmanager
def _progress(total: int, enabled: bool) -> Iterator[Callable[[str], None]]:
    """Yields ``advance(status)``; with ``enabled``, a bar of runs done, their outcomes and
    an ETA on stderr."""
    if not enabled:
        yield lambda status: None
        return
    bar = Progress(TextColumn("sweep"), BarColumn(), MofNCompleteColumn(), TextColumn("{task.fields[tally]}"),
                   TimeElapsedColumn(), TimeRemainingColumn(), console=Console(stderr=True))
    task = bar.add_task("sweep", total=total, tally="")
    ended: Counter = Counter()

    def advance(status: str) -> None:
        ended[status] += 1
        bar.update(task, advance=1, tally=", ".join(f"{n} {s}" for s, n in ended.items()))

    with bar:
        yield advance


def _drive(manifest: Manifest, jobs: list[Job], executor: Executor, slots: int,
           advance: Callable[[str], None], stop: _Stop) -> None:
    """Keep ``slots`` runs in flight, so a run marked running is one, and record each end; after
    a stop signal start no more and wait for those in flight."""
    queue: deque[Job] = deque(jobs)
    flying: dict = {}
    try:
        while flying or (queue and stop.signum is None):
            while queue and len(flying) < slots and stop.signum is None:
                job = queue.popleft()
                flying[executor.submit(execute, job)] = job
                manifest.update(job.run_id, status="running")
            done, _ = wait(flying, return_when=FIRST_COMPLETED)
            for future in done:
                run_id = flying.pop(future).run_id
                manifest.update(run_id, **_ended(future))
                advance(manifest.runs[run_id].status)
    finally:
        for job in flying.values():  # the sweep stopped waiting for them
            manifest.update(job.run_id, **_as_left(job))


def _as_left(job: Job) -> dict:
    """The record of a run the sweep stopped waiting for: what its dataset says if it finished,
    else interrupted (a rerun resumes it from its checkpoint)."""
    status, message = dataset_status(job.dataset)
    if status in FINISHED:
        return {"status": status, "message": message}
    return {"status": INTERRUPTED, "message": "the sweep stopped before this run ended"}


def _ended(future) -> dict:
    try:
        return asdict(future.result())
    except Exception as exc:  # the worker itself failed: a lost Dask worker, a broken pool
        return {"status": FAILED, "message": f"worker error: {exc!r}"}


@contextmanager
def _folder_lock(out: Path) -> Iterator[None]:
    """One sweep at a time per folder: two would run the same runs into the same files."""
    try:
        fh = open(usable_folder(out) / ".lock", "w")
    except OSError as exc:
        raise CaseError(f"--out {out}: cannot write there ({exc.strerror}); name a folder you can write to") from None
    with fh:
        try:
            fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            raise CaseError(f"{out}: another sweep is running in this folder") from None
        yield
