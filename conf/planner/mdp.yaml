# Skill game "MDP policy" (thesis section 5.2): one human model pooled from p_m% skilled data.
defaults:
  - planner_schema
  - _self_

name: mdp
factory:
  _target_: hybridsa.planners.make.fixed_policy   # budgetless: no budget sweep
  policy:
    _target_: hybridsa.planners.baselines.mdp_baselines.MixedHumanMDPPolicy
    _partial_: true     # called with model=<the planning model>
