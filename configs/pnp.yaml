%YAML:1.0
# Frontend only (the PnP + RANSAC odometry), for comparison with the bundle adjustment.
odometry:
  mode: pnp
