# @package _global_
# Seed Ch.7 Fig. 5-6: fixed-path navigation, 4 robots x 8 segments, bidding (alpha 0.99, horizon one
# segment) vs Dahiya et al.'s Whittle-index allocation, over random maps (a sweep of map_seed) with a
# hidden human θ drawn per episode. Returns are the 4 robots' total: divide by 4 for the seed's
# "average reward per robot"; benchmarks/chapters/ch7_pooled.py pools the maps.
# Quick (default): 25 maps x 4 episodes, 0.02 s per decision (~3 min).
# Full:  python eval/evaluate.py experiment=ch7_nav_fixed eval.episodes=10 planner.budget=0.2 \
#          'experiment.sweep={domain.factory.map_seed:[0,1,...,99]}' (write the list out)
#        (seed: >= 100 maps, 2 min per bid)
defaults:
  - /planner@baselines.dahiya_whittle: dahiya_whittle
  - override /domain: nav_fixed
  - override /planner: bidding_nav

experiment:
  name: ch7_nav_fixed
  sweep:
    domain.factory.map_seed: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24]
  plot: {x: map_seed, logx: false, xlabel: "map", ylabel: "total reward of the 4 robots",
         title: "Fixed-path navigation (seed Fig. 5-6)"}

eval:
  seed_per_setting: true   # each random map meets its own humans and worlds
  episodes: 4

planner:
  name: bidding               # the bidding row, labelled as in the committed episodes
  budget: 0.02
