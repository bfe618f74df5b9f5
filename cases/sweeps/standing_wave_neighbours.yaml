# The standing wave's dependence on the number of neighbours: h/dx = 4/3, 1.6 and 2 at 40
# particles per wavelength, wave Reynolds number 500, MG and Morris.
base: ../standing_wave.yaml
grid:
  physics.viscous: [monaghan_gingold, morris]
  discretization.h_over_dx: [1.3333333333333333, 1.6, 2.0]
set:
  discretization.resolution: 40
  fluid.nu: 3.96994e-4
