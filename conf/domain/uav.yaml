# UAV surveillance (seed Ch.4 Examples 1-5): four waypoints on a square, toured W1->W2->W3->W4.
# n_f_d: the world's fatigue parameter (eq. 2); n_f_m: the planning model's ("same" = n_f_d).
# num_waypoints and max_steps make the small, truncated instance for exact solvers.
defaults:
  - domain_schema
  - _self_

name: uav
factory:
  _target_: hybridsa.domains.uav.make_uav_problem
  n_f_d: 3
  n_f_m: same
  num_waypoints: 4
  max_steps: 100
