estimator:
  model: underwater
  lag: 0.3
