# The rotating patch for the validation report: the paper's figure 4, MG and Morris against
# the exact 1D solution, R/dx = 25 and 50, t in [0, 20] s.
base: ../rotating_patch.yaml
set: {time.t_end: 20.0, output.every: 0.25}
grid:
  physics.viscous: [monaghan_gingold, morris]
  discretization.resolution: [25, 50]
