# 2D Taylor-Green vortex (issue 14) in the periodic unit box, Re = U L / nu = 100:
# u = U e^{bt} (-cos 2 pi x sin 2 pi y, sin 2 pi x cos 2 pi y), b = -8 pi^2 / Re, E_k ~ e^{2bt}
# (2b = -1.579 s^-1). No wall, no free surface: the interior limit of the viscous operators.
# c0 = 10 U (Mach 0.1); t_end = 1 s, E_k falls to e^{-1.58} = 21% of its start.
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
  boundaries:
    - name: periodic
      period: [1.0, 1.0]
time:
  t_end: 1.0
  integrator: rk4
output:
  every: 0.05
  diagnostics: [energy, energy_budget, energy_rates, momentum, reference, velocity_error]
