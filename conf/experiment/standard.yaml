# @package _global_
# POMCP at two budgets vs a random policy on a standard POMDP chosen with domain=..., e.g.
#   python eval/evaluate.py experiment=standard domain=rocksample_7_8
#   python eval/evaluate.py experiment=standard domain=tag eval.episodes=20
# Rollouts are sequential: the engine's batched rollouts cache per (s, x, depth) key, which rarely
# recurs with 10^2-10^4 hidden states (RockSample(7, 8): ~14x slower batched, measured).
defaults:
  - /planner@baselines.random: random
  - override /planner: pomcp

experiment:
  name: standard
  plot: {x: budget, logx: true, xlabel: "simulations per decision", ylabel: "mean discounted return"}

eval:
  episodes: 10

planner:
  budget: [100, 1000]
  settings:
    max_depth: 30
    exploration: 10.0    # rewards span [-10, 10] (Tag, RockSample)
  factory:
    evaluator:
      _target_: hybridsa.planners.search.evaluators.RandomRollout
      batched: false
