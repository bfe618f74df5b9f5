base: base.yaml
set: {discretization.resolution: 6, time.t_end: 0.01, output.every: 0.005, output.diagnostics: [energy]}
grid:
  fluid.nu: [0.05]
