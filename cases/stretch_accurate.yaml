# The stretching square (Colagrossi et al. 2011, test B; Re = 20, MG) at the cheapest setting found
# whose E_k/E_k0 stays within 1% of the continuum's at every recorded t A0 in [0, 1] (issue 18):
# delta-SPH (Antuono) and a neighbour number that grows with resolution, h ~ dx^(1/2) from
# h/dx = 4/3 at L/dx = 20 (h/dx = 3.27 here, about 300 neighbours), L/dx = 120, kick-drift-kick.
# Why: at a fixed h/dx = 4/3 MG's quadrature error on the stretched lattice is a constant (-20% at
# L/dx 320); at a growing h/dx it shrinks, and the late error falls with resolution. Free-surface
# particle shifting gives the same gaps here (largest 0.984% with it, 0.983% without) at 3.5x the
# cost, so it is left out (docs/validation.md, "Where sphflow stands").
# As shipped, against the independent continuum solution (Taylor-Hood finite elements,
# docs/continuum.md), the gap (E_k/E_k0)_SPH / (E_k/E_k0)_continuum - 1 is +0.81% / +0.98% / +0.75% /
# +0.21% at t A0 = 0.25 / 0.5 / 0.75 / 1, largest +0.983% at t A0 = 0.48 (E_k(1)/E_k0 = 0.1849
# against the continuum's 0.1845); the initial viscous power is 5.0% below the exact -4 mu A0^2 L^2.
# 14,400 particles, 1,602 right-hand sides: 429 s wall, 285 s of CPU on one numba thread,
# 2026-12-20, load about 3 on 2 cores.
# measured: viscous_power_error -5.02e-02 at t=0 (exact -4 mu A0^2 L^2)
# measured: kinetic_energy_error +8.14e-03 at t=0.25 (continuum solution, docs/continuum.md)
# measured: kinetic_energy_error +9.81e-03 at t=0.5 (continuum solution, docs/continuum.md)
# measured: kinetic_energy_error +7.48e-03 at t=0.75 (continuum solution, docs/continuum.md)
# measured: kinetic_energy_error +2.09e-03 at t=1 (continuum solution, docs/continuum.md)
# command: sphflow run cases/stretch_accurate.yaml --out runs && python tests/test_case_headers.py cases/stretch_accurate.yaml runs/stretch_accurate.nc
name: stretch_accurate
scene:
  name: square_patch
  L: 1.0
  A0: 1.0
fluid:
  rho0: 1.0
  nu: 0.05
  c0: 10.0
discretization:
  resolution: 120
  kernel: gaussian
  h_over_dx: 1.3333333333333333
  h_scaling: {exponent: 0.5, reference_resolution: 20}
physics:
  viscous: monaghan_gingold
  density_diffusion: antuono
time:
  t_end: 1.0
  integrator: kick_drift_kick
  cfl: 0.5
output:
  every: 0.01
  diagnostics: [energy, dissipation, momentum, reference]
