# Resolution study of the stretching square patch: MG and Morris at L/dx = 20, 40, 80, each
# refinement halving the output interval so every run records the same times.
base: ../stretch.yaml
set: {time.t_end: 0.5}
grid:
  physics.viscous: [monaghan_gingold, morris]
zip:
  - discretization.resolution: [20, 40, 80]
    output.every: [0.02, 0.01, 0.005]
