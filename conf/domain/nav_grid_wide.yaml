# Generalised grid navigation with the ranges of nav_fixed_wide: weak robots, human success from
# 0.1 to 1.0 (see nav_fixed_wide.yaml).
defaults:
  - nav_grid_hard
  - _self_

name: nav_grid_wide
factory:
  human: {P_I: [0.1, 1.0], P_II: [0.1, 1.0], Q_II: [0.1, 1.0]}
