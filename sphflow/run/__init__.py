"""One run: the time loop, health checks, stop signals, progress, the run end to end and its outcome record.

Imports nothing, so the console script's entry (:mod:`sphflow.run.stopping`) stays standard-library only."""
