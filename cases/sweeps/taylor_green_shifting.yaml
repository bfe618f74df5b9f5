# Taylor-Green vortex at Re = 100 (issue 14) with and without Fickian particle shifting
# (delta+-SPH form: D = 4 h max|u| dt, tensile term R = 0.2, n = 4, first-order correction of
# u and rho), MG and Morris at three resolutions: without shifting the lattice start disorders
# from t ~ 0.15 s; with it the E_k error stays at the operators' lattice level.
base: ../taylor_green.yaml
grid:
  physics.viscous: [monaghan_gingold, morris]
  physics.shifting: [null, fickian]
  discretization.resolution: [25, 50, 100]
