# uav_continuous with the BA-MOMDP as the problem's model (issue #20: nets over Dirichlet counts).
# The world is the continuous-tiredness UAV (n_t); the model discretises tiredness to `levels` and learns the
# level dynamics with Dirichlet counts (seed Ch.6 Def. 7), as conf/planner/ba_momdp.yaml does.
defaults:
  - domain_schema
  - _self_

name: uav_continuous_ba
factory:
  _target_: hybridsa.domains.uav_continuous.make_uav_ba_problem
  n_t: 5
  sigma: 0.1
  num_waypoints: 4
  max_steps: 100
  levels: [0.0, 0.3333333333333333, 0.6666666666666666, 1.0]
  top_k: 100
  prior: 1.0
