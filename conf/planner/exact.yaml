# The exact Bayes-optimal finite-horizon policy (planners/exact.py); the horizon is the
# problem's max_steps. Refuses with a clear message when the belief tree is too large.
defaults:
  - planner_schema
  - _self_

name: exact
factory:
  _target_: hybridsa.planners.make.exact   # budgetless
  max_entries: 2000000
