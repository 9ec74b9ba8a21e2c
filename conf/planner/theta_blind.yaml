# θ-blind baseline: the optimal policy at the prior-mean θ (mode prior_mean), or the
# best θ-independent policy found (mode stationary / plugin; hybridsa/planners/baselines/theta_baselines.py).
# Budgetless (a policy table, no search).
defaults:
  - planner_schema
  - _self_

name: theta_blind
factory:
  _target_: hybridsa.planners.baselines.theta_baselines.theta_blind_planner
  mode: prior_mean        # prior_mean | plugin | stationary
  num_draws: 64           # prior draws for plugin / stationary (seeded, the same every episode)
