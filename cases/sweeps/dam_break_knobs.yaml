# The dam break's knobs at L/dx 40, one change each from the case as shipped
# (docs/validation/dam_break.md, "Knobs"): free-slip walls, alpha 0.02, no delta-SPH.
base: ../dam_break.yaml
set:
  output.snapshots: false
zip:
  - name: [shipped, freeslip, alpha002, nodelta]
    physics.boundaries: [[dummy_wall], [{name: dummy_wall, slip: free_slip}], [dummy_wall], [dummy_wall]]
    physics.viscous.alpha: [0.1, 0.1, 0.02, 0.1]
    physics.density_diffusion: [antuono, antuono, antuono, null]
