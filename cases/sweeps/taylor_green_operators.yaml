# Taylor-Green vortex at Re = 100 for `sphflow report`: MG and Morris at three resolutions to
# t = 0.5 s (the lattice start disorders from t ~ 0.15 s; L/dx = 100 breaks down before 1 s).
base: ../taylor_green.yaml
set:
  time.t_end: 0.5
grid:
  physics.viscous: [monaghan_gingold, morris]
  discretization.resolution: [25, 50, 100]
