# UAV with continuous hidden tiredness (seed Ch.6 §6.2): Ch.4's map and photo models, θ = (1 - s_h, s_h)
# mixing the alert (0.9) and tired (0.3) human, Δs_h ~ N(1/n, sigma²) per human action, clipped to [0, 1];
# -60 per step, γ = 1. n_t: the world's average tasks to tiredness; n_m: the problem's model ("same" = n_t).
# sigma is our choice (the seed gives none). Planners build their own models/beliefs (conf/planner/cont_momdp.yaml).
defaults:
  - domain_schema
  - _self_

name: uav_continuous
factory:
  _target_: hybridsa.domains.uav_continuous.make_uav_continuous_problem
  n_t: 5
  n_m: same
  sigma: 0.1
  num_waypoints: 4
  max_steps: 100
  num_particles: 200
