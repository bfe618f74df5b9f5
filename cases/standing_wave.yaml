# A small viscous standing gravity wave over a no-slip bottom, periodic along x, free surface on
# top (Colagrossi, Souto-Iglesias, Antuono & Marrone, Phys. Rev. E 87, 023302, 2013). Wavelength
# 1 m, depth 0.5 m (kh = pi), a k = 0.031; nu sets the wave Reynolds number omega0 / (nu k^2) = 500.
# The mechanical energy relative to rest decays at the exact linear rate (scene reference).
name: standing_wave
scene:
  name: standing_wave
  wavelength: 1.0
  depth: 0.5
  amplitude: 0.005
  bottom: no_slip
fluid:
  rho0: 1000.0
  nu: 3.96994e-4
  c0: 22.15
discretization:
  resolution: 40
  kernel: gaussian
  h_over_dx: 1.3333333333333333
physics:
  viscous: monaghan_gingold
  forces:
    - name: gravity
      g: [0.0, -9.81]
  boundaries:
    - name: dummy_wall
      slip: no_slip
    - name: periodic
      period: [1.0, null]
time:
  t_end: 4.0
  integrator: rk4
output:
  every: 0.02
  diagnostics: [energy, energy_budget, energy_rates, wave_energy, mode_amplitude, dissipation, momentum, wall_force]
