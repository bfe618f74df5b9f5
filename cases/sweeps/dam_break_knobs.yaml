# The dam break's knobs over resolution (issue 22, "convergence and knobs"; docs/validation/dam_break.md,
# "Sweeps"): L/dx 20 and 40, the viscous form (Monaghan's artificial viscosity alpha = 0.1 as
# shipped; Monaghan & Gingold and Morris with water's nu = 1e-6, the case's fluid.nu) and
# delta-SPH (Antuono's, as shipped) on and off. Everything else as cases/dam_break.yaml ships it
# (no-slip dummy walls with the clamped wall pressure, kick-drift-kick, to T = 4). L/dx 80 is a
# single run on the page (11 min of CPU), not part of this grid.
# sphflow sweep cases/sweeps/dam_break_knobs.yaml --out sweeps/dam_knobs --workers 1
# sphflow report sweeps/dam_knobs --accuracy surge_front_error   # the table, the Pareto of the front error against wall time
base: ../dam_break.yaml
set:
  output.snapshots: false
grid:
  discretization.resolution: [20, 40]
  physics.density_diffusion: [antuono, null]
zip:
  - physics.viscous: [{name: artificial, alpha: 0.1}, {name: monaghan_gingold}, {name: morris}]
