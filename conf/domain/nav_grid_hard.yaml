# Generalised grid navigation (seed Ch.7 §6.2.1) with the ranges of nav_fixed_hard: weak robots,
# a wide human range (see nav_fixed_hard.yaml).
defaults:
  - nav_grid
  - _self_

name: nav_grid_hard
factory:
  max_steps: 400
  human: {P_I: [0.3, 1.0], P_II: [0.3, 1.0], Q_II: [0.3, 1.0]}
  robot: {1: [0.3, 0.6], 2: [0.2, 0.5]}
