# @package _global_
# Seed Ch.7 Fig. 7: generalised 5 x 5 grid navigation, k = 2..8 robots, bidding vs Dahiya et al.
# Returns are the k robots' total (benchmarks/chapters/ch7_pooled.py divides by k and pools the maps).
# Quick (default): k = 2..8, 6 maps x 2 episodes each, 0.02 s per decision (~4 min).
# Full:  python eval/evaluate.py experiment=ch7_nav_general eval.episodes=10 planner.budget=0.2 \
#          'experiment.sweep={domain.factory.num_robots:[2,3,4,5,6,7,8],domain.factory.map_seed:[0,1,...,29]}'
defaults:
  - /planner@baselines.dahiya_whittle: dahiya_whittle
  - override /domain: nav_grid
  - override /planner: bidding_nav

experiment:
  name: ch7_nav_general
  sweep:
    domain.factory.num_robots: [2, 3, 4, 5, 6, 7, 8]
    domain.factory.map_seed: [0, 1, 2, 3, 4, 5]
  plot: {x: num_robots, logx: false, xlabel: "robots k", ylabel: "total reward of the k robots",
         title: "Generalised grid navigation (seed Fig. 7)"}

eval:
  seed_per_setting: true   # each random map meets its own humans and worlds
  episodes: 2

planner:
  name: bidding               # the bidding row, labelled as in the committed episodes
  budget: 0.02
