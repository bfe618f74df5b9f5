# Lid-driven square cavity at Re = U L / nu = 100 (Ghia, Ghia & Shin, J. Comput. Phys. 48, 1982):
# a unit box, dummy walls on three sides and a lid sliding at U = 1 m/s. c0 = 10 U (Mach 0.1).
# t_end = 20 s = 20 L/U: nearly steady from 10 s (E_k within 2% over 10-20 s; docs/validation/cavity.md).
# Re = 1000: cases/sweeps/cavity_re1000.yaml (nu = 1e-3, 40 s, density diffusion).
# As shipped (MG, L/dx = 40), against Ghia et al.'s tables I (u on x = 0.5) and II (v on y = 0.5)
# at their 15 interior points, per lid speed (ghia_deviation, one frame): RMS 1.01% (table I) and
# 1.53% (table II) at t = 20 s; the frames of 10-20 s scatter by 0.3-0.6% (table I 1.02% +- 0.34%),
# and their mean profile is within 0.48% / 0.69% RMS (0.83% / 1.02% max;
# python docs/validation_walls.py on the snapshots). Reproduced: Ghia's profiles to about 1%,
# MG and Morris alike (Morris 1.20% / 0.57% on the mean profile). Not resolved by one frame:
# the order of convergence (docs/validation/cavity.md, "Lid-driven cavity").
# measured: ghia_table_I_rms +1.013e-02 at t=20 (Ghia, Ghia & Shin 1982, table I)
# measured: ghia_table_II_rms +1.532e-02 at t=20 (Ghia, Ghia & Shin 1982, table II)
# command: sphflow run cases/cavity.yaml --out runs && python tests/test_case_headers.py cases/cavity.yaml runs/cavity.nc
# (965 s wall, 60 s of CPU, one numba thread, load average 20 on 2 cores, 2026-12-20)
name: cavity
scene:
  name: lid_driven_cavity
  L: 1.0
  U: 1.0
fluid:
  rho0: 1.0
  nu: 0.01
  c0: 10.0
discretization:
  resolution: 40
  kernel: gaussian
  h_over_dx: 1.3333333333333333
physics:
  viscous: monaghan_gingold
  boundaries:
    - dummy_wall
time:
  t_end: 20.0
  integrator: kick_drift_kick
output:
  every: 0.5
  snapshots: true
  snapshot_every: 5.0
  diagnostics: [energy, energy_budget, energy_rates, momentum, wall_force, ghia_deviation]
