# @package _global_
# POMCP at several budgets vs a random policy vs listen-twice-then-open, on the continuing Tiger.
defaults:
  - /planner@baselines.random: random
  - /planner@baselines.listen_twice: listen_twice
  - /planner@baselines.exact: exact
  - override /domain: tiger
  - override /planner: pomcp

experiment:
  name: tiger
  reference: exact
  plot: {x: budget, logx: true, xlabel: "simulations per decision", ylabel: "mean discounted return (10 steps)"}

planner:
  budget: [10, 100, 1000, 5000]
  settings:
    max_depth: 10
    exploration: 400.0  # c=50 (pomdp_py's example) under-explores: regret ~20 at 10^4 sims on 8-step Tiger
