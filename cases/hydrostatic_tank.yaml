# Water at rest in a tank (walls on three sides, free surface on top): the fluid must stay at rest
# and keep the hydrostatic pressure p = rho0 g (H - y). Dummy walls after Adami, Hu & Adams (2012).
# H = 1 m, W = 2 m, g = 9.81 m/s^2, c0 = 10 sqrt(g H); t_end = 10 sqrt(H / g). The viscosity
# (Re = sqrt(g H) H / nu = 313) and the Antuono density diffusion only damp the start-up
# acoustic transient of the lattice next to the walls; the exact answer is rest.
name: hydrostatic_tank
scene:
  name: hydrostatic_tank
  H: 1.0
  W: 2.0
  g: 9.81
fluid:
  rho0: 1000.0
  nu: 1.0e-2
  c0: 31.32091953
discretization:
  resolution: 40
  kernel: gaussian
  h_over_dx: 1.3333333333333333
physics:
  viscous: monaghan_gingold
  density_diffusion: antuono
  forces:
    - name: gravity
      g: [0.0, -9.81]
  boundaries:
    - dummy_wall
time:
  t_end: 3.19275428
  integrator: rk4
  cfl: 0.5
output:
  every: 0.1
  snapshots: true
  diagnostics: [energy, energy_budget, energy_rates, dissipation, momentum, wall_force, pressure_error]
