# The rotating patch for the validation report: the paper's figure 4, MG and Morris against
# the exact 1D solution, R/dx = 25 and 50, particles on rings or on a clipped lattice,
# t in [0, 20] s. About 10 minutes on 2 cores.
base: ../rotating_patch.yaml
set: {time.t_end: 20.0, output.every: 0.25}
grid:
  scene.layout: [rings, lattice]
  physics.viscous: [monaghan_gingold, morris]
  discretization.resolution: [25, 50]
