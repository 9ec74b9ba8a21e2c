# The Ch.7 bidding system for navigation: horizon 1 (one segment = up to the next waypoint, seed
# §6.2.2) then V_i, alpha = 0.99 as the thesis. Budget: the whole system's per decision.
defaults:
  - planner_schema
  - _self_

name: bidding_nav
budget: 0.02
settings:
  max_depth: 50
  exploration: 5.0      # environment-reward units (costs 2 .. 4 per step); scaled by 1 - alpha
  selection: ucb1
  reuse_tree: false
  final: q
factory:
  _target_: hybridsa.planners.search.bidding.make_bidding_planner
  alpha: 0.99
  horizon: 1
  expected_rewards: true
  rollout: autonomy
  parallel: false
  workers: 2
  backend: ${backend}     # eval.yaml: auto (each robot's search compiled where it lowers) | python | compiled
  rescue_value: posterior   # V_i of a stuck robot at the posterior-mean human (see planners/bidding.py)
