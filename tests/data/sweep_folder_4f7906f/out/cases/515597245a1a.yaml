name: 515597245a1a
scene:
  name: square_patch
  L: 1.0
  A0: 1.0
fluid:
  rho0: 1.0
  nu: 0.05
  c0: 10.0
discretization:
  resolution: 6
  kernel: gaussian
  h_over_dx: 1.3333333333333333
physics:
  viscous: monaghan_gingold
  equation_of_state: linear
  density_diffusion: null
  forces: []
  boundaries: []
time:
  t_end: 0.01
  integrator: rk4
  cfl: 0.5
  viscous_number: null
  force_number: 0.25
output:
  every: 0.005
  diagnostics:
  - energy
  snapshots: false
  snapshot_every: null
  checkpoint_every: null
health:
  max_density_deviation: 0.5
  max_extent_growth: 20.0
