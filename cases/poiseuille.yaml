# Start-up of plane Poiseuille flow (Morris, Fox & Zhu, J. Comput. Phys. 136, 1997): a channel of
# width L = 1 mm between no-slip dummy walls, periodic along x, driven from rest by F = 2e-4 m/s^2.
# u0 = F L^2 / (8 nu) = 2.5e-5 m/s, Re = u0 L / nu = 0.025; t_end = 1 s, about ten viscous times.
# As shipped (Morris, the operator of that paper, L/dx = 20, h/dx = 4/3), against the exact series
# (velocity_error, relative L2): 1.34% off at 1 s, 0.95% at L/dx = 40, converging to Morris's own
# lattice limit 1/0.9908 - 1 = 0.93% (its eps = 0.01 regularisation; tests/test_poiseuille.py,
# cases/sweeps/poiseuille.yaml). Monaghan & Gingold (--set physics.viscous=monaghan_gingold) does
# NOT converge to the exact profile here: 6.54% at L/dx = 20 and 6.5-6.6% at every L/dx from 15 to
# 40, the flow of its lattice viscosity 0.9325 nu on a lattice-aligned shear; with more neighbours
# (--set discretization.h_over_dx=2.0) 0.71% at L/dx = 20, 1.00% at 40, towards its lattice limit
# there (shear factor 0.980: 2.0%). docs/validation/channels.md, "Poiseuille start-up".
# measured: velocity_error_l2 +1.344e-02 at t=1 (exact start-up series, docs/channel_references.md)
# command: sphflow run cases/poiseuille.yaml --out runs && python tests/test_case_headers.py cases/poiseuille.yaml runs/poiseuille.nc
# (the other settings: the same with --set physics.viscous=monaghan_gingold or --set
# discretization.h_over_dx=2.0, and --set discretization.resolution=40; velocity_error_l2 at t = 1 s)
# (30.5 s wall, 20 s of CPU, one numba thread, load average 5-6 on 2 cores, 2026-12-21)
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
  viscous: morris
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
