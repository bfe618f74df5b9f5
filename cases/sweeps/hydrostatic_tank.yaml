# The hydrostatic tank (dummy walls, gravity, Antuono density diffusion) for MG and Morris at
# three resolutions, against the exact hydrostatic pressure (`pressure_error`) for `sphflow report`.
base: ../hydrostatic_tank.yaml
set:
  output.snapshots: false
grid:
  physics.viscous: [monaghan_gingold, morris]
  discretization.resolution: [20, 30, 40]
