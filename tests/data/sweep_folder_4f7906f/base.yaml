# Stretching square patch (Colagrossi et al. 2011, test B): u = A0 (x, -y), free surface all round.
# Re = L A0 / nu = 20; c0 = 10 A0 L; the renormalised Gaussian with h/dx = 4/3.
# As shipped (MG, L/dx = 80), against the independent continuum solution (reference diagnostic;
# Taylor-Hood finite elements, docs/continuum.md, E_k to 4e-7): the initial viscous power is
# +2.49% off the exact -4 mu A0^2 L^2 (the paper's "about 5%": reproduced, tending to the lattice
# factor +4.9%); E_k is 2.7% low at t A0 = 0.2, 9.3% at 0.5 and 23.1% at 1 (E_k(1)/E_k0 = 0.1418
# against the continuum's 0.1845). Not reproduced: the paper's MG E_k error below 1% (-26.5%,
# -23.1%, -21.1%, -20.0% at L/dx = 40, 80, 160, 320; h/dx = 2 with delta-SPH: -4.6% at 80;
# docs/validation.md tables 1 and 4).
# measured: viscous_power_error +2.487e-02 at t=0 (exact -4 mu A0^2 L^2)
# measured: kinetic_energy_error -2.312e-01 at t=1 (continuum solution, docs/continuum.md)
# command: sphflow run cases/stretch.yaml --out runs && python tests/test_case_headers.py cases/stretch.yaml runs/stretch.nc
# (846 s wall, 55 s of CPU, one numba thread, load average 20-25 on 2 cores, 2026-12-20)
name: stretch
scene:
  name: square_patch
  L: 1.0
  A0: 1.0
fluid:
  rho0: 1.0
  nu: 0.05
  c0: 10.0
discretization:
  resolution: 80
  kernel: gaussian
  h_over_dx: 1.3333333333333333
physics:
  viscous: monaghan_gingold
  density_diffusion: null  # none; e.g. molteni_colagrossi, antuono, or {name: antuono, delta: 0.1}
time:
  t_end: 1.0
  integrator: rk4
  cfl: 0.5
output:
  every: 0.01
  # reference: E_k and its rates against the continuum solution (docs/continuum.md) where Re = 20
  diagnostics: [energy, dissipation, momentum, reference]
