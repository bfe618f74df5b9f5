# Start-up of plane Couette flow (Morris, Fox & Zhu, J. Comput. Phys. 136, 1997): a channel of
# width L = 1 mm between a fixed dummy wall (y < 0) and one sliding at U0 = 2.5e-5 m/s along x
# (y > L), periodic along x. Re = U0 L / nu = 0.025; t_end = 1 s = L^2/nu (steady to 5e-5 U0).
# As shipped (MG, L/dx = 20), against the exact start-up series (velocity_error, relative L2):
# the steady profile is reproduced to 0.29% at 1 s, converging (0.37%, 0.29%, 0.18%, 0.11% at
# L/dx = 15, 20, 30, 40); the start-up is not: 2.5% at t = 0.05 s at every resolution, the
# start-up at MG's lattice viscosity 0.9325 nu (Morris: 0.66%, converging to 0.36%;
# cases/sweeps/couette.yaml, docs/validation/channels.md "Couette start-up").
# measured: velocity_error_l2 +2.929e-03 at t=1 (exact start-up series, docs/channel_references.md)
# measured: velocity_error_l2 +2.507e-02 at t=0.05 (exact start-up series)
# command: sphflow run cases/couette.yaml --out runs && python tests/test_case_headers.py cases/couette.yaml runs/couette.nc
# (134 s wall, 8 s of CPU, one numba thread, load average 17 on 2 cores, 2026-12-20)
name: couette
scene:
  name: couette
  L: 1.0e-3
  length: 1.0e-3
  U0: 2.5e-5
fluid:
  rho0: 1000.0
  nu: 1.0e-6
  c0: 1.0e-2
discretization:
  resolution: 20
  kernel: gaussian
  h_over_dx: 1.3333333333333333
physics:
  viscous: monaghan_gingold
  boundaries:
    - dummy_wall
    - name: periodic
      period: [1.0e-3, null]
time:
  t_end: 1.0
  integrator: rk4
output:
  every: 0.05
  diagnostics: [energy, energy_budget, energy_rates, momentum, wall_force, velocity_error]
