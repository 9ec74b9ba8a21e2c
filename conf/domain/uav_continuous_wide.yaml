# The Ch.6 UAV (uav_continuous.yaml) with a wide tiredness drift, sigma = 0.3 instead of 0.1: humans tire at very
# different rates, so what the photos reveal about the tiredness is worth something. The seed does not give sigma.
# At sigma = 0.1 the clairvoyant and θ-blind references tie (docs/learned/hundredth_beliefs.md, "How much room"),
# so no planner that infers θ can show anything there; at 0.3 they are 10 apart.
defaults:
  - domain_schema
  - _self_

name: uav_continuous_wide
factory:
  _target_: hybridsa.domains.uav_continuous.make_uav_continuous_problem
  n_t: 5
  n_m: same
  sigma: 0.3
  num_waypoints: 4
  max_steps: 100
  num_particles: 200
