# Base of the stability-at-the-extremes matrix (docs/stability.md, tests/test_extremes.py): the
# free stretching square of cases/stretch.yaml (no body force, Re = L A0 / nu = 20, max speed
# A0 L / sqrt(2) = 0.707 m/s, c0 = 10 A0 L = 14.1 x that) at CI size, with particle snapshots
# so the elastic energy of the compressed fluid can be added to E_k. The matrix varies one
# setting at a time with --set.
name: extreme_square
scene:
  name: square_patch
  L: 1.0
  A0: 1.0
fluid:
  rho0: 1.0
  nu: 0.05
  c0: 10.0
discretization:
  resolution: 12
  kernel: gaussian
  h_over_dx: 1.3333333333333333
physics:
  viscous: monaghan_gingold
time:
  t_end: 0.2
  cfl: 0.5
output:
  every: 0.02
  diagnostics: [energy, momentum]
  snapshots: true
