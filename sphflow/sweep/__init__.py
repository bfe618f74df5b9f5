"""Sweeps: many runs of one case from a YAML grid, on a local process pool or on Dask.

A sweep file goes through the modules in the order it is used, each one job:
``spec`` (the sweep file read, every run resolved, composed and named; what it will cost),
``manifest`` (the folder's record of every run), ``executors`` (the runs on a pool or Dask,
the stop signals), ``child`` (one run as a ``sphflow run`` child process and its outcome
record), ``combine`` (``sweep.nc``); then ``sphflow report``: ``summary`` (the runs' errors,
orders and fronts), ``report`` (report.md, tables, csv) and ``figures`` (its plots). A sweep
folder DIR holds::

    manifest.json          one record per run (id, grid values, status, wall time, log),
                           rewritten atomically on every change
    cases/<id>.yaml        the resolved case of a run
    runs/<id>.nc           its run dataset, and runs/<id>.outcome.json, how its child ended
    logs/<id>.log          its stdout and stderr, for people
    sweep.nc               the combined dataset

The package imports none of them, so the pool's workers load only ``child``.
"""
