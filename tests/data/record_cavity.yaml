name: cavity
scene:
  name: lid_driven_cavity
  L: 1.0
  U: 1.0
fluid:
  rho0: 1.0
  nu: 0.01
  c0: 10.0
discretization:
  resolution: 40
  kernel: gaussian
  h_over_dx: 1.3333333333333333
physics:
  viscous: monaghan_gingold
  equation_of_state: linear
  density_diffusion: null
  forces: []
  boundaries:
  - dummy_wall
time:
  t_end: 20.0
  integrator: kick_drift_kick
  cfl: 0.5
  viscous_number: null
  force_number: 0.25
output:
  every: 0.5
  diagnostics:
  - energy
  - energy_budget
  - energy_rates
  - momentum
  - wall_force
  - ghia_deviation
  snapshots: true
  snapshot_every: 5.0
  checkpoint_every: null
health:
  max_density_deviation: 0.5
  max_extent_growth: 20.0
