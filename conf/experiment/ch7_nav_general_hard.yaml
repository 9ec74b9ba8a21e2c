# @package _global_
# ch7_nav_general on nav_grid_hard (weak robots, wide human range: the regime of the seed's returns).
defaults:
  - ch7_nav_general
  - override /domain: nav_grid_hard

experiment:
  name: ch7_nav_general_hard
