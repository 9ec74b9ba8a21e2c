# The Ch.7 bidding system (planners/bidding.py) for the sequential tasks: each robot's BAMCP on
# its own SA model, horizon 2 then V_i, variance bonus weight alpha (eq. 7). The budget is the
# whole system's per decision (float: seconds), shared by the robots.
defaults:
  - planner_schema
  - _self_

name: bidding_seq
budget: 0.02
settings:
  max_depth: 50
  exploration: 0.5      # in environment-reward units (task rewards 0.1 .. 1); scaled by 1 - alpha
  selection: ucb1
  reuse_tree: false
  final: q
factory:
  _target_: hybridsa.planners.search.bidding.make_bidding_planner
  alpha: 0.5
  horizon: 2
  expected_rewards: true
  rollout: autonomy
  parallel: false
  workers: 2
  backend: ${backend}     # eval.yaml: auto (each robot's search compiled where it lowers) | python | compiled
