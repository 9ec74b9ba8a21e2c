# @package _global_
# ch7_nav_fixed on nav_fixed_hard (weak robots, wide human range: the regime of the seed's returns).
# Quick (default): 25 maps x 4 episodes. Full (>= 100 maps, the seed's count):
#   python eval/evaluate.py experiment=ch7_nav_fixed_hard eval.episodes=2 \
#     'experiment.sweep={domain.factory.map_seed:[0,1,...,99]}'
defaults:
  - ch7_nav_fixed
  - override /domain: nav_fixed_hard

experiment:
  name: ch7_nav_fixed_hard
