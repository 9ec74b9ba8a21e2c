# Clairvoyant baseline: the optimal policy at the true θ, told through
# planner.observe_truth(x) by run_episode. Budgetless (an exact policy table, no search).
defaults:
  - planner_schema
  - _self_

name: clairvoyant
factory:
  _target_: hybridsa.planners.baselines.theta_baselines.clairvoyant_planner
