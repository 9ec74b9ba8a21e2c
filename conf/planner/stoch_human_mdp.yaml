# Stochastic Human MDP: observable-profile MDP policy fed a profile sampled per eq. 2 after each action.
defaults:
  - planner_schema
  - _self_

name: stoch_human_mdp
kind: policy
policy:
  _target_: hybridsa.planners.mdp_baselines.StochasticHumanPolicy
