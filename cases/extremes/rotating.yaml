# The rotating circular patch of cases/rotating_patch.yaml (held by the radial body force
# g = -beta^2 r e_r, Re = 256) at CI size for the stability matrix (docs/stability.md): the
# lattice layout (every particle's volume is dx^2), particle snapshots for the energy budget
# E_k + E_e + sum m beta^2 r^2 / 2.
# What it is checked against: in the matrix, physics only (that energy never grows,
# docs/stability.md). As shipped the exact series solution (docs/validation.md, test A) applies:
# at R/dx = 10 MG's initial viscous power is 0.928 of the exact rate, and E_k/E_k0 is 0.007% above
# the exact decay at t = 0.2 s (E_k itself 1.07% above: +1.06% is the lattice's quadrature of
# E_k(0), which the gap does not count).
# A CI-size run, not a validation (cases/rotating_patch.yaml is the full size).
# measured: initial_viscous_power_over_exact +9.283e-01 at t=0 (exact series solution, dE_k/dt at t = 0)
# measured: reference_kinetic_energy_error +6.696e-05 at t=0.2 (exact series solution)
# command: sphflow run cases/extremes/rotating.yaml --out runs && python tests/test_case_headers.py cases/extremes/rotating.yaml runs/extreme_rotating.nc
# (8 s wall, 1.6 s of CPU, one numba thread, load average 17 on 2 cores, 2026-12-20)
name: extreme_rotating
scene:
  name: circular_patch
  R: 1.0
  l2: 0.1
  omega0: 1.0
  beta: 0.39269908169872414
  layout: lattice
fluid:
  rho0: 1.0
  nu: 0.001
  c0: 3.0
discretization:
  resolution: 10
  kernel: gaussian
  h_over_dx: 1.3333333333333333
physics:
  viscous: monaghan_gingold
  forces:
    - name: radial
      beta: 0.39269908169872414
time:
  t_end: 0.2
  cfl: 0.5
output:
  every: 0.02
  diagnostics: [energy, momentum]
  snapshots: true
