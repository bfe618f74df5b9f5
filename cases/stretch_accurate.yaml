# The stretching square (Colagrossi et al. 2011, test B; Re = 20, MG) at the cheapest setting found
# whose E_k/E_k0 stays within 1% of the continuum's at every recorded t A0 in [0, 1] (issue 18):
# delta-SPH (Antuono), Fickian particle shifting with the free-surface treatment (docs/numerics.md)
# and a neighbour number that grows with resolution, h ~ dx^(1/2) from h/dx = 4/3 at L/dx = 20
# (h/dx = 3.27 here), L/dx = 120, kick-drift-kick. Why: at h/dx = 4/3 MG over-dissipates on the
# stretched lattice before shifting regularises it; at larger h/dx that early error is gone and
# the late one falls with resolution (docs/validation.md, "Where sphflow stands"). At these h/dx
# the growing neighbour number does the work, not the shifting: at L/dx 80 (h/dx 2.67) shifting
# moves the gap at t A0 = 1 from -1.19% to -1.15% only (docs/continuum/budget.py on both runs).
# As shipped, against the independent continuum solution (Taylor-Hood finite elements,
# docs/continuum.md), the gap (E_k/E_k0)_SPH / (E_k/E_k0)_continuum - 1 is +0.81% / +0.98% / +0.76% /
# +0.24% at t A0 = 0.25 / 0.5 / 0.75 / 1, largest +0.984% at t A0 = 0.48 (E_k(1)/E_k0 = 0.1849
# against the continuum's 0.1845); the initial viscous power is 5.0% below the exact -4 mu A0^2 L^2
# (the shifted lattice starts as the plain one, at h/dx 3.27). 14,400 particles, 3,101 right-hand
# sides: 1,114 s wall, 992 s of CPU on one numba thread, 2026-12-20, load about 3 on 2 cores.
# measured: viscous_power_error -5.02e-02 at t=0 (exact -4 mu A0^2 L^2)
# measured: kinetic_energy_error +8.13e-03 at t=0.25 (continuum solution, docs/continuum.md)
# measured: kinetic_energy_error +9.82e-03 at t=0.5 (continuum solution, docs/continuum.md)
# measured: kinetic_energy_error +7.57e-03 at t=0.75 (continuum solution, docs/continuum.md)
# measured: kinetic_energy_error +2.36e-03 at t=1 (continuum solution, docs/continuum.md)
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
  shifting: {name: fickian, free_surface: true}
time:
  t_end: 1.0
  integrator: kick_drift_kick
  cfl: 0.5
output:
  every: 0.01
  diagnostics: [energy, dissipation, momentum, reference]
