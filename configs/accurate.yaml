%YAML:1.0
# Accuracy first: more features, a longer window, offline batch refinement.
odometry:
  refine: true
features:
  max_features: 3000
window:
  size: 10
  solve_every: 2
backend:
  max_iterations: 20
