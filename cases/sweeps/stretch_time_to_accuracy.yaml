# The time-to-accuracy front of the stretching square (issue 18): for each formulation, the cost
# (wall time, particle right-hand sides) of keeping E_k/E_k0 within 10/5/2/1% of the continuum's at
# every recorded t A0 in [0, 1]. `sphflow report DIR` writes DIR/time_to_accuracy.csv, its table
# and figure. Formulations (the zip group; resolution is the grid):
#   paper      h/dx = 4/3, no density diffusion, no shifting (the paper's setting)
#   delta2     h/dx = 2, delta-SPH (the best setting before shifting)
#   shift43    h/dx = 4/3, delta-SPH, Fickian shifting with the free-surface treatment
#   shift2     h/dx = 2, delta-SPH, shifting
#   grow       h/dx = 4/3 at L/dx = 20, h ~ dx^(1/2) (h/dx 1.89, 2.67 at 40, 80), delta-SPH, shifting
#   c20        shift43 with c0 = 20 A0 L (half the Mach number, twice the steps)
# Every run steps with kick-drift-kick (the energy history of RK4 with half the right-hand sides).
base: ../stretch.yaml
set:
  time.integrator: kick_drift_kick
zip:
  - name: [paper, delta2, shift43, shift2, grow, c20]
    discretization.h_over_dx: [1.3333333333333333, 2.0, 1.3333333333333333, 2.0, 1.3333333333333333, 1.3333333333333333]
    physics.density_diffusion: [null, antuono, antuono, antuono, antuono, antuono]
    physics.shifting: [null, null, &shift {name: fickian, free_surface: true}, *shift, *shift, *shift]
    discretization.h_scaling: [null, null, null, null, {exponent: 0.5, reference_resolution: 20}, null]
    fluid.c0: [10.0, 10.0, 10.0, 10.0, 10.0, 20.0]
grid:
  discretization.resolution: [20, 40, 80]
