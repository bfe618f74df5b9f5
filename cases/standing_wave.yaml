# A small viscous standing gravity wave over a no-slip bottom, periodic along x, free surface on
# top (Colagrossi, Souto-Iglesias, Antuono & Marrone, Phys. Rev. E 87, 023302, 2013). Wavelength
# 1 m, depth 0.5 m (kh = pi), a k = 0.031; nu sets the wave Reynolds number omega0 / (nu k^2) = 500.
# That paper finds a spurious extra decay of such a wave unless the kernel has enough neighbours: so h/dx = 1.6.
# As shipped (MG, lambda/dx = 40, h/dx = 1.6), against the exact linear rate of the scene's
# reference (reference_energy_decay_rate, a 5x5 determinant checked against Lamb art. 349): the
# energy of the mode amplitude B(t) decays at 1.101 times the exact rate (fitted after 0.4 s;
# the frequency 1.4% low). At h/dx = 4/3 this run decays at 1.84 times the exact rate (a lattice
# mode of sliding particle rows, docs/notes/standing_wave_row_sliding.md); h/dx = 1.6 gives 0.94-1.12 of it at
# Re_w 50-5000 (cases/sweeps/standing_wave_h16.yaml). Not a decay measure: the mechanical energy
# relative to rest (wave_energy), whose acoustic swings of 0.05-0.1 J/m swamp the wave's 0.061 J/m
# (its fit reads -1.0 times the exact rate here); it is recorded for the energy budget.
# measured: mode_decay_rate_over_exact +1.101e+00 at t=4 (exact linear decay rate, scene reference)
# command: sphflow run cases/standing_wave.yaml --out runs && python tests/test_case_headers.py cases/standing_wave.yaml runs/standing_wave.nc
# (727 s wall, 42 s of CPU, one numba thread, load average 16-25 on 2 cores, 2026-12-20)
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
  h_over_dx: 1.6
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
