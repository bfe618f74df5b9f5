# Taylor-Green vortex at Re = 100 (issue 14) for MG and Morris at three resolutions, with and
# without density diffusion (the lattice start disorders from t ~ 0.15 s; docs/validation/taylor_green.md).
base: ../taylor_green.yaml
set:
  physics.shifting: null   # the case ships fickian shifting; this sweep is the unshifted lattice
grid:
  physics.viscous: [monaghan_gingold, morris]
  physics.density_diffusion: [null, antuono]
  discretization.resolution: [25, 50, 100]
