# @package _global_
# ch7_nav_general on nav_grid_wide (weak robots, human success from 0.1 to 1.0).
# The run in docs/ch7.md: eval.episodes=4 eval.workers=2
#   'experiment.sweep={domain.factory.num_robots:[2,3,4,5,6,7,8],domain.factory.map_seed:[0,1,...,14]}'
defaults:
  - ch7_nav_general
  - override /domain: nav_grid_wide

experiment:
  name: ch7_nav_general_wide
