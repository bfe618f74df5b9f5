# Start-up of plane Couette flow (Morris, Fox & Zhu, J. Comput. Phys. 136, 1997): a channel of
# width L = 1 mm between a fixed dummy wall (y < 0) and one sliding at U0 = 2.5e-5 m/s along x
# (y > L), periodic along x. Re = U0 L / nu = 0.025; t_end = 1 s = L^2/nu (steady to 5e-5 U0).
name: couette
scene:
  name: couette
  L: 1.0e-3
  length: 1.0e-3
  U0: 2.5e-5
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
