# The standing wave at 80 particles per wavelength (3,840 particles, about 10 min a run on one
# core), for MG and Morris at wave Reynolds numbers 50, 500 and 5000: the third resolution of
# standing_wave.yaml.
base: ../standing_wave.yaml
grid:
  physics.viscous: [monaghan_gingold, morris]
  fluid.nu: [3.96994e-4, 3.96994e-3, 3.96994e-5]
set:
  discretization.resolution: 80
