%YAML:1.0
odometry:
  mode: pnp
  : pnp
  seed: 3
features:
  e_factor: 1.2
fronthreads: 1
