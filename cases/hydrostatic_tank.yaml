# Water at rest in a tank (walls on three sides, free surface on top): the fluid must stay at rest
# and keep the hydrostatic pressure p = rho0 g (H - y). Dummy walls after Adami, Hu & Adams (2012).
# H = 1 m, W = 2 m, g = 9.81 m/s^2, c0 = 10 sqrt(g H); t_end = 10 sqrt(H / g). The viscosity
# (Re = sqrt(g H) H / nu = 313) and the Antuono density diffusion only damp the start-up
# acoustic transient of the lattice next to the walls; the exact answer is rest.
# The weakly compressible fluid's own rest state (its masses weigh p = rho0 g z (1 + g z / (2 c0^2))
# at depth z) is not rho0 g (H - y): pressure_compressibility, a closed form, puts it 0.386% (L2)
# and 0.49% (max) above it before SPH makes any error. As shipped (MG, H/dx = 40) at t_end the
# pressure is 0.54% (L2) from rho0 g (H - y) (pressure_error; 0.70% max, the surface rows) and
# 0.23% from its own rest state (pressure_equilibrium_error, the scheme's error); the largest
# speed over the run is 0.19% of sqrt(g H). Reproduced: rest, and the hydrostatic pressure to
# 0.54% L2 (the model's compressibility alone is 0.39%). Against rho0 g (H - y) the L2 levels off
# (0.73%, 0.60%, 0.54% at H/dx 20, 24, 40) as the compressibility does not fall with dx; the
# scheme's own error does (0.57%, 0.43%, 0.23%; docs/validation/hydrostatic_tank.md, "Hydrostatic tank").
# measured: pressure_error_l2 +5.387e-03 at t=3.19275428 (incompressible p = rho0 g (H - y))
# measured: pressure_equilibrium_error_l2 +2.313e-03 at t=3.19275428 (the fluid's compressible rest state)
# measured: pressure_compressibility_l2 +3.862e-03 at t=3.19275428 (closed form against rho0 g (H - y))
# command: sphflow run cases/hydrostatic_tank.yaml --out runs && python tests/test_case_headers.py cases/hydrostatic_tank.yaml runs/hydrostatic_tank.nc
# (3070 s wall, 220 s of CPU, one numba thread, load average 12-25 on 2 cores, 2026-12-20)
name: hydrostatic_tank
scene:
  name: hydrostatic_tank
  H: 1.0
  W: 2.0
  g: 9.81
fluid:
  rho0: 1000.0
  nu: 1.0e-2
  c0: 31.32091953
discretization:
  resolution: 40
  kernel: gaussian
  h_over_dx: 1.3333333333333333
physics:
  viscous: monaghan_gingold
  density_diffusion: antuono
  forces:
    - name: gravity
      g: [0.0, -9.81]
  boundaries:
    - dummy_wall
time:
  t_end: 3.19275428
  integrator: rk4
  cfl: 0.5
output:
  every: 0.1
  snapshots: true
  diagnostics: [energy, energy_budget, energy_rates, dissipation, momentum, wall_force, pressure_error]
