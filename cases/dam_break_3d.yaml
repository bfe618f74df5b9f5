# The dam break in 3D (issue 22): the column of cases/dam_break.yaml (L = 0.146 m wide, 2L high,
# tank 4L long, Martin & Moyce 1952 n^2 = 2, Koshizuka & Oka 1996) as a slab W = 0.1022 m = 14 dx
# deep along z, periodic along z: a plane flow computed by the 3D path (walls, the periodic seam,
# the 3D kernel), comparable frame by frame with the 2D case. Periodic rather than between side
# walls: a slab this thin between no-slip side walls would be a channel whose walls hold the surge
# back, not the experiment (whose tank was wider than the column is long); 14 dx is the thinnest
# period the neighbour search takes (three kernel supports with skin). `--set scene.spanwise=walls`
# (and no periodic handler) closes the slab with side walls instead, at least two kernel supports
# apart. L/dx 20, end walls 2L high (the column's height: enough until the surge reaches the far
# wall, T ~ 3.3), to T = 3.3; everything else as the 2D case ships it (artificial viscosity alpha
# 0.1, delta-SPH, no-slip dummy walls with the clamped wall pressure, kick-drift-kick). 11,200
# fluid and 9,408 wall particles, 1,513 steps.
# Measured (this file, 2026-12-21): the front against the experiments' mean at T = 1, 2, 3:
# +5.1%, +3.2%, -1.0%; largest over the compared frames (T = 1 to 3.2) +7.0% at T = 1.2. The 2D
# case at the same L/dx and tank: +4.4%, +2.3%, -2.0%, largest +6.3%: the slab's front is 0.6-1.1%
# of the mean ahead of the plane's at every compared frame. No particle past a wall (0.000 dx).
# Cost: 404 s of CPU on one core (the 3D loop's first compilation, 13 s, included; 1531 s wall at
# load average 5-9 on 2 cores), 12.5 us of CPU a particle-step against the 2D case's 1.6
# (docs/validation/dam_break.md, "The 3D dam break").
# measured: surge_front_error +5.07e-02 at t=0.08626347 (experiments' mean, Martin & Moyce 1952 and Koshizuka & Oka 1996)
# measured: surge_front_error +3.17e-02 at t=0.17252694 (experiments' mean, Martin & Moyce 1952 and Koshizuka & Oka 1996)
# measured: surge_front_error -1.02e-02 at t=0.25879041 (experiments' mean, Martin & Moyce 1952 and Koshizuka & Oka 1996)
# command: sphflow run cases/dam_break_3d.yaml --out runs && python tests/test_case_headers.py cases/dam_break_3d.yaml runs/dam_break_3d.nc
# command: python docs/validation/dam_break_front.py runs/dam_break_3d.nc   # the front table, each experiment, the max over T >= 1
name: dam_break_3d
scene:
  name: dam_break
  L: 0.146
  dim: 3
  depth: 0.1022
  spanwise: periodic
  tank_height: 0.292
fluid:
  rho0: 1000.0
  nu: 1.0e-6
  c0: 23.9354
discretization:
  resolution: 20
  kernel: gaussian
  h_over_dx: 1.3333333333333333
physics:
  viscous:
    name: artificial
    alpha: 0.1
  density_diffusion: antuono
  forces:
    - name: gravity
      g: [0.0, -9.81, 0.0]
  boundaries:
    - name: dummy_wall
      nonnegative_pressure: true
    - name: periodic
      period: [0.0, 0.0, 0.1022]
time:
  t_end: 0.284669451
  integrator: kick_drift_kick
output:
  every: 0.008626347
  snapshots: true
  snapshot_every: 0.043131735
  diagnostics: [energy, energy_budget, energy_rates, momentum, wall_force, surge_front, column_height, particles_outside]
