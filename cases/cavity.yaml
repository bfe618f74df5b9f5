# Lid-driven square cavity at Re = U L / nu = 100 (Ghia, Ghia & Shin, J. Comput. Phys. 48, 1982):
# a unit box, dummy walls on three sides and a lid sliding at U = 1 m/s. c0 = 10 U (Mach 0.1).
# t_end = 20 s = 20 L/U: nearly steady from 10 s (E_k within 2% over 10-20 s; docs/validation-walls.md).
# Re = 1000: cases/sweeps/cavity_re1000.yaml (nu = 1e-3, 40 s, density diffusion).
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
  boundaries:
    - dummy_wall
time:
  t_end: 20.0
  integrator: kick_drift_kick
output:
  every: 0.5
  snapshots: true
  snapshot_every: 5.0
  diagnostics: [energy, energy_budget, energy_rates, momentum, wall_force, ghia_deviation]
