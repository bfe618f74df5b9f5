# Base of the stability-at-the-extremes matrix (docs/stability.md, tests/test_extremes.py): the
# free stretching square of cases/stretch.yaml (no body force, Re = L A0 / nu = 20, max speed
# A0 L / sqrt(2) = 0.707 m/s, c0 = 10 A0 L = 14.1 x that) at CI size, with particle snapshots
# so the elastic energy of the compressed fluid can be added to E_k. The matrix varies one
# setting at a time with --set.
# What it is checked against: in the matrix, physics only (the mechanical energy never grows,
# docs/stability.md), as its cells leave Re = 20. As shipped (Re = 20) the continuum solution
# (docs/continuum.md) applies: at L/dx = 12 MG's initial viscous power is 0.890 of the exact
# -4 mu A0^2 L^2 and E_k/E_k0 is 1.48% below the continuum's at t A0 = 0.2 (E_k itself 2.1% below:
# the lattice's quadrature of E_k(0), 0.65%, is not counted in the gap); reproduced: neither to
# the paper's 1% at this size (a CI-size run, not a validation; cases/stretch.yaml is the full size).
# measured: initial_viscous_power_over_exact +8.902e-01 at t=0 (exact -4 mu A0^2 L^2, PHYSICS.md 5.3)
# measured: reference_kinetic_energy_error -1.483e-02 at t=0.2 (continuum solution, docs/continuum.md)
# command: sphflow run cases/extremes/square.yaml --out runs && python tests/test_case_headers.py cases/extremes/square.yaml runs/extreme_square.nc
# (34 s wall, 3 s of CPU, one numba thread, load average 17 on 2 cores, 2026-12-20)
name: extreme_square
scene:
  name: square_patch
  L: 1.0
  A0: 1.0
fluid:
  rho0: 1.0
  nu: 0.05
  c0: 10.0
discretization:
  resolution: 12
  kernel: gaussian
  h_over_dx: 1.3333333333333333
physics:
  viscous: monaghan_gingold
time:
  t_end: 0.2
  cfl: 0.5
output:
  every: 0.02
  diagnostics: [energy, momentum]
  snapshots: true
