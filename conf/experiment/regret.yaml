# @package _global_
# POMCP (pure, random rollouts) vs the exact Bayes-optimal value: regret vs budget.
# One instance per run; sweep instances with Hydra's multirun:
#   python eval/evaluate.py -m experiment=regret domain=tiger_h8
# Full protocol: eval.episodes=500 planner.budget=[10,100,1000,10000,100000]
defaults:
  - /planner@baselines.exact: exact
  - override /domain: tiger_h8
  - override /planner: pomcp

experiment:
  name: regret
  reference: exact
  plot: {x: budget, y: regret, logx: true, xlabel: "simulations per decision"}

eval:
  episodes: 200

planner:
  budget: [10, 100, 1000, 10000]
  settings:
    max_depth: 8
    exploration: 400.0  # c=50 (pomdp_py's example) leaves a regret of ~20 even at 10^4 sims
