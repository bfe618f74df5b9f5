# Start-up of plane Poiseuille flow (Morris, Fox & Zhu, J. Comput. Phys. 136, 1997): a channel of
# width L = 1 mm between no-slip dummy walls, periodic along x, driven from rest by F = 2e-4 m/s^2.
# u0 = F L^2 / (8 nu) = 2.5e-5 m/s, Re = u0 L / nu = 0.025; t_end = 1 s, about ten viscous times.
name: poiseuille
scene:
  name: poiseuille
  L: 1.0e-3
  length: 1.0e-3
  F: 2.0e-4
fluid:
  rho0: 1000.0
  nu: 1.0e-6
  c0: 1.0e-2
discretization:
  resolution: 20
  kernel: gaussian
  h_over_dx: 1.3333333333333333
physics:
  viscous: monaghan_gingold
  forces:
    - name: gravity
      g: [2.0e-4, 0.0]
  boundaries:
    - dummy_wall
    - name: periodic
      period: [1.0e-3, null]
time:
  t_end: 1.0
  integrator: rk4
output:
  every: 0.05
  diagnostics: [energy, energy_budget, energy_rates, momentum, wall_force, velocity_error]
