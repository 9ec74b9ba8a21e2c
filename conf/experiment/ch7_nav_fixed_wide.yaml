# @package _global_
# ch7_nav_fixed on nav_fixed_wide (weak robots, human success from 0.1 to 1.0).
# Full (>= 100 maps): add eval.episodes=2 'experiment.sweep={domain.factory.map_seed:[0,1,...,99]}'
defaults:
  - ch7_nav_fixed
  - override /domain: nav_fixed_wide

experiment:
  name: ch7_nav_fixed_wide
