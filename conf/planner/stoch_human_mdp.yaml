# Stochastic Human MDP: observable-profile MDP policy fed a profile sampled per eq. 2 after each action.
defaults:
  - planner_schema
  - _self_

name: stoch_human_mdp
factory:
  _target_: hybridsa.planners.make.fixed_policy   # budgetless: no budget sweep
  policy:
    _target_: hybridsa.planners.baselines.mdp_baselines.StochasticHumanPolicy
    _partial_: true     # called with model=<the planning model>
