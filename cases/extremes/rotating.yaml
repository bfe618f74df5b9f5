# The rotating circular patch of cases/rotating_patch.yaml (held by the radial body force
# g = -beta^2 r e_r, Re = 256) at CI size for the stability matrix (docs/stability.md): the
# lattice layout (every particle's volume is dx^2), particle snapshots for the energy budget
# E_k + E_e + sum m beta^2 r^2 / 2.
name: extreme_rotating
scene:
  name: circular_patch
  R: 1.0
  l2: 0.1
  omega0: 1.0
  beta: 0.39269908169872414
  layout: lattice
fluid:
  rho0: 1.0
  nu: 0.001
  c0: 3.0
discretization:
  resolution: 10
  kernel: gaussian
  h_over_dx: 1.3333333333333333
physics:
  viscous: monaghan_gingold
  forces:
    - name: radial
      beta: 0.39269908169872414
time:
  t_end: 0.2
  cfl: 0.5
output:
  every: 0.02
  diagnostics: [energy, momentum]
  snapshots: true
