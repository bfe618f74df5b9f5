# The dam break at two resolutions (docs/validation/dam_break.md: 20 s and 2 min wall on one core;
# L/dx 80 to T = 3.3 took 11 min and is a single run there). `sphflow report` on it tabulates
# surge_front_error (against the experiments' mean, from T = 1 to the far wall) beside wall time.
base: ../dam_break.yaml
set:
  output.snapshots: false
grid:
  discretization.resolution: [20, 40]
