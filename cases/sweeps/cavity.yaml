# Lid-driven cavity at Re = 100 against Ghia et al. (1982) for MG, Morris, Espanol-Revenga and
# Takeda at three
# resolutions; snapshots every 1 s for the time-averaged centreline profiles.
base: ../cavity.yaml
grid:
  physics.viscous: [monaghan_gingold, morris, espanol_revenga, takeda]
  discretization.resolution: [20, 30, 40]
  output.snapshot_every: [1.0]
