# The wide-drift Ch.6 UAV (uav_continuous_wide.yaml, sigma = 0.3) on a longer tour: 6 waypoints instead of 4
# (our variant; the seed's map has 4).  Why: on 4 waypoints pure search reaches its plateau by ~50 simulations
# (0.3 ms), so no planner can win at equal time there (docs/learned/hundredth_beliefs.md, "Ch.6 at equal time, on a tour long enough"); a longer
# tour gives random rollouts more steps to spread over and needs more search for the same decision.
defaults:
  - domain_schema
  - _self_

name: uav_continuous_wide6
factory:
  _target_: hybridsa.domains.uav_continuous.make_uav_continuous_problem
  n_t: 5
  n_m: same
  sigma: 0.3
  num_waypoints: 6
  max_steps: 100
  num_particles: 200
