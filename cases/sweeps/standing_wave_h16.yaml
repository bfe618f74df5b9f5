# The standing wave with h/dx = 1.6 (more neighbours than the default 4/3), where the extra
# decay of standing_wave.yaml at 40 particles per wavelength is absent: MG and Morris at wave
# Reynolds numbers 50, 500 and 5000, at 20 and 40 particles per wavelength.
base: ../standing_wave.yaml
grid:
  fluid.nu: [3.96994e-3, 3.96994e-4, 3.96994e-5]
  discretization.resolution: [20, 40]
  physics.viscous: [monaghan_gingold, morris]
set:
  discretization.h_over_dx: 1.6
