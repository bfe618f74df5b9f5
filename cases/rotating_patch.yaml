# Rotating circular patch (Colagrossi et al. 2011, test A): a disc of radius R with non-uniform
# vorticity, omega(r, 0) = omega0 [l2/(l2 + r^2) + 2 l2 R r/(l2 + R^2)^2], held together by the
# radial body force g = -beta^2 r e_r. Re = R^2 omega(R, 0) / nu = 256. At the free surface
# n.D.n = 0, so MG's free-surface singularity is absent and MG dissipates correctly; Morris adds
# a spurious drag -2 pi mu R^2 omega(R)^2 (3.4 x the exact rate at t = 0).
# As shipped (MG, R/dx = 50, rings), against the exact series solution (reference diagnostic):
# the viscous power starts 5.16% below the exact rate (MG's lattice anisotropy at h/dx = 4/3,
# PHYSICS.md 4.4), the largest offset of the run (+1.3% at 20 s); E_k is +0.16% at t = 0 (the
# rings' quadrature of E_k(0)) and +0.25% at 20 s, its largest, so the gap of E_k/E_k0 to the
# exact decay (kinetic_energy_error, each side over its own E_k(0)) is +0.09% at 20 s. Reproduced:
# MG on the exact curve, E_k within 0.25% over 20 s and P_V within 5.2% (docs/validation.md table 3).
# measured: viscous_power_error -5.157e-02 at t=0 (exact series solution, docs/validation.md)
# measured: kinetic_energy_error +9.408e-04 at t=20 (exact series solution)
# command: sphflow run cases/rotating_patch.yaml --out runs && python tests/test_case_headers.py cases/rotating_patch.yaml runs/rotating_patch.nc
# (1220 s wall, 252 s of CPU, one numba thread, load average 4-25 on 2 cores, 2026-12-20; the run
# was stopped twice and resumed, which ends bit for bit as an uninterrupted one)
name: rotating_patch
scene:
  name: circular_patch
  R: 1.0
  l2: 0.1
  omega0: 1.0
  beta: 0.39269908169872414   # pi / 8 [1/s]
  layout: rings               # smooth in time; a clipped lattice starts closer (MG P_V -1.2% vs
                              # -5.2% at R/dx = 50) but its ragged rim reorganises near t = 4 s (+15%)
fluid:
  rho0: 1.0
  nu: 0.001
  c0: 3.0                     # 10 x max(|u|, sqrt(p_max / rho0)) ~ 10 x 0.3
discretization:
  resolution: 50              # R / dx
  kernel: gaussian
  h_over_dx: 1.3333333333333333
physics:
  viscous: monaghan_gingold
  forces:
    - name: radial
      beta: 0.39269908169872414
time:
  t_end: 20.0
  cfl: 0.5
output:
  every: 0.5
  diagnostics: [energy, dissipation, momentum, reference]
