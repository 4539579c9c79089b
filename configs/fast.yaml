%YAML:1.0
# Speed first: fewer features, a smaller window, fewer solver iterations.
features:
  max_features: 1200
window:
  size: 6
  solve_every: 3
backend:
  max_iterations: 3
