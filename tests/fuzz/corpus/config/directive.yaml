%YAML:1.0
odometry:
  mode: pnp
  seed: 3
features:
  type: orb
  max_features: 1500
  scale_factor: 1.2
frontend:
  threads: 1
