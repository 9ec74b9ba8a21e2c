# The seed's modified Grid5 (Ch.5): 5x5, reset square next to the goal, cost 1 per step,
# θ = (θ1, θ2) ~ U[0,1]^2 per run; the exact belief without degree reduction (seed setting).
defaults:
  - domain_schema
  - _self_

name: grid5
factory:
  _target_: hybridsa.domains.grid5.make_grid5_problem
  alpha: [0.1, 0.2, 0.3, 0.5, 0.8]    # α_x per column (scales θ1)
  beta: [0.8, 0.5, 0.3, 0.2, 0.1]     # β_y per row (scales θ2)
  max_steps: 100
  degree_cap: null
