# 2D Taylor-Green vortex (issue 14) in the periodic unit box, Re = U L / nu = 100:
# u = U e^{bt} (-cos 2 pi x sin 2 pi y, sin 2 pi x cos 2 pi y), b = -8 pi^2 / Re, E_k ~ e^{2bt}
# (2b = -1.579 s^-1). No wall, no free surface: the interior limit of the viscous operators.
# c0 = 10 U (Mach 0.1); t_end = 1 s, E_k falls to e^{-1.58} = 21% of its start.
# Fickian particle shifting is on: without it (physics.shifting: none) the lattice start
# disorders from t = 0.1-0.2 s and at L/dx = 50 E_k ends 91% below exact at 1 s, its decay rate
# fitted over the run (ln E_k, frames every 0.05 s) 2.65 times the exact one (+165%);
# cases/sweeps/taylor_green_shifting.yaml keeps that failure beside the cure.
# As shipped (MG, L/dx = 50), against the exact solution (reference, velocity_error): E_k is
# +1.32% above exact at 1 s (fitted decay rate 1.2% slower than exact), the L2 velocity error
# 1.0%. Reproduced: the exact decay to 1.3%. Not reproduced: convergence, E_k at 1 s stays at
# +1.3% at L/dx = 100 (docs/validation/taylor_green.md, "Taylor-Green vortex with and without shifting").
# measured: kinetic_energy_error +1.317e-02 at t=1 (exact E_0 e^{2bt})
# measured: velocity_error_l2 +9.989e-03 at t=1 (exact velocity field)
# command: sphflow run cases/taylor_green.yaml --out runs && python tests/test_case_headers.py cases/taylor_green.yaml runs/taylor_green.nc
# (218 s wall, 21 s of CPU, one numba thread, load average 13-16 on 2 cores, 2026-12-20)
name: taylor_green
scene:
  name: taylor_green
  L: 1.0
  U: 1.0
fluid:
  rho0: 1.0
  nu: 0.01
  c0: 10.0
discretization:
  resolution: 50
  kernel: gaussian
  h_over_dx: 1.3333333333333333
physics:
  viscous: monaghan_gingold
  shifting: fickian
  boundaries:
    - name: periodic
      period: [1.0, 1.0]
time:
  t_end: 1.0
  integrator: rk4
output:
  every: 0.05
  diagnostics: [energy, energy_budget, energy_rates, momentum, reference, velocity_error]
