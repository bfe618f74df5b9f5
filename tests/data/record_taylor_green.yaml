name: taylor_green
scene:
  name: taylor_green
  L: 1.0
  U: 1.0
fluid:
  rho0: 1.0
  nu: 0.01
  c0: 10.0
discretization:
  resolution: 50
  kernel: gaussian
  h_over_dx: 1.3333333333333333
physics:
  viscous: monaghan_gingold
  equation_of_state: linear
  density_diffusion: null
  shifting: fickian
  forces: []
  boundaries:
  - name: periodic
    period:
    - 1.0
    - 1.0
time:
  t_end: 1.0
  integrator: rk4
  cfl: 0.5
  viscous_number: null
  force_number: 0.25
output:
  every: 0.05
  diagnostics:
  - energy
  - energy_budget
  - energy_rates
  - momentum
  - reference
  - velocity_error
  snapshots: false
  snapshot_every: null
  checkpoint_every: null
health:
  max_density_deviation: 0.5
  max_extent_growth: 20.0
