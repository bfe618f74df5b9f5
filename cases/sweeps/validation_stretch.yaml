# The stretching square for the validation report (docs/validation.md): the paper's figure 7.
# MG and Morris at L/dx = 20 to 160, t A0 in [0, 1], delta-SPH off (the default case).
# About 12 minutes on 2 cores (the two L/dx = 160 runs dominate).
base: ../stretch.yaml
set: {output.every: 0.02}
grid:
  physics.viscous: [monaghan_gingold, morris]
  discretization.resolution: [20, 40, 80, 160]
