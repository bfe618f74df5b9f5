# The dam-break impact of Buchner (2002, PhD thesis TU Delft) and Colagrossi & Landrini (J. Comput.
# Phys. 191, 2003): a water column H = 0.6 m high and 2H wide at rest against the left wall of a
# tank 5.35H long (3.21 m: 5.366H = 3.2196 m is no whole number of spacings at H/dx 20 or 40; the
# wall stands 9.6 mm nearer, the impact T = 0.01-0.03 earlier), end walls 3H high,
# open top; dummy walls (Adami et al. 2012, no-slip) on the floor and both ends. The same scene as
# cases/dam_break.yaml with other sizes (L = 2H is the column's width). T = t sqrt(g / H) = 8 at
# t_end; a frame every T = 0.02 (the sensor is read at the frames), snapshots every T = 0.4.
# Water: rho0 = 1000, c0 = 10 sqrt(2 g H) = 34.31 m/s (as dam_break.yaml: ten times the free-fall
# speed from the column's top). Viscosity: Monaghan's artificial viscosity, alpha = 0.1 on approaching
# pairs, as dam_break.yaml and PySPH's and DualSPHysics's dam breaks ship it (fluid.nu only sets a
# time-step limit that does not bind); delta-SPH: Antuono's diffusion, delta 0.1. Of the knobs tried
# at H/dx 20 and 40 (docs/validation/dam_break.md) this is the one that runs to T = 8: alpha = 0.02
# (Marrone et al. 2011) diverges at T = 6.8 at H/dx 40, free-slip walls at T = 4.2-5.3.
# The walls' own velocity in their viscous pairs (dummy_wall slip: wall_velocity, PySPH's and
# DualSPHysics' practice) completes too but arrives at T = 3.02 (2.95 with nonnegative_pressure)
# at H/dx 40, its budget open by 2.5-7.2e-2: not shipped either.
# NOT REPRODUCED as shipped: the impact comes 30% late and the plateau after it is half of Buchner's
# (the no-slip walls' artificial viscosity acts as a floor friction that takes 36% of the potential
# energy released; free-slip walls arrive on time but let particles through: docs/validation/
# dam_break.md, "the wall defect"). The case is here to measure that, not as a validated result.
# Measured (H/dx 40, this file; impact_probe, Buchner's sensor P1 at 160 mm on the far wall):
# impact time (p / (rho g H) reaching 0.1) T = 3.22 against Buchner's 2.48; peak 0.59 (0.69);
# plateau (mean over T = 3.5-5) 0.26 (0.54); H/dx 20: 3.43, 4.50 (a sampled spike), 0.17. The far
# wall's pressure force peaks at F / (rho g H^2) = 1.02 at T = 2.94 (the surge's tip, below the
# sensor). Robustness: the run reaches T = 8; 2 fluid particles end past a wall surface, the deepest
# 0.80 dx (among the first wall layer), from T = 4.7 (particles_outside). The energy budget closes
# to 2.6e-4 of the largest flow (sphflow budget).
# measured: impact_pressure +2.6852e-01 at t=0.98923874 (Buchner 2002, sensor P1)
# measured: far_wall_force +2.4573e-01 at t=1.23654842 (no measured force: the pressure integrated up the far wall)
# measured: particles_outside 2 at t=1.97847747 (zero expected)
# command: sphflow run cases/dam_break_impact.yaml --out runs && python tests/test_case_headers.py cases/dam_break_impact.yaml runs/dam_break_impact.nc
# command: python docs/validation/dam_break_impact.py runs/dam_break_impact.nc   # the figures against Buchner's
# (475 s wall, 108 s of CPU, one numba thread, load average 7-8 on 2 cores, 2026-12-20; 223 s and 80 s at 6-7)
name: dam_break_impact
scene:
  name: dam_break
  L: 1.2
  column_height: 0.6
  tank_length: 3.21
  tank_height: 1.8
fluid:
  rho0: 1000.0
  nu: 1.0e-6
  c0: 34.3103
discretization:
  resolution: 80
  kernel: gaussian
  h_over_dx: 1.3333333333333333
physics:
  viscous:
    name: artificial
    alpha: 0.1
  density_diffusion: antuono
  forces:
    - name: gravity
      g: [0.0, -9.81]
  boundaries:
    - dummy_wall
time:
  t_end: 1.97847747
  integrator: kick_drift_kick
output:
  every: 0.0049461937
  snapshots: true
  snapshot_every: 0.098923874
  diagnostics: [energy, energy_budget, energy_rates, momentum, wall_force, particles_outside, impact_probe]
