# A 2 x 2 sweep that runs in seconds, for tests: MG and Morris at L/dx = 6 and 8.
# output.every differs along the zip group, so sweep.nc's time axis is a union; the axis
# profile gives it a profile dimension too.
base: ../stretch.yaml
set:
  time.t_end: 0.02
  output.diagnostics: [energy, dissipation, momentum, {name: axis_profile, points: 11}]
grid:
  physics.viscous: [monaghan_gingold, morris]
zip:
  - discretization.resolution: [6, 8]
    output.every: [0.01, 0.005]
