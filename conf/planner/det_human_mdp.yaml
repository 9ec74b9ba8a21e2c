# Feng et al.'s Deterministic Human MDP: profile observable, tired after exactly n_f^m human tasks.
defaults:
  - planner_schema
  - _self_

name: det_human_mdp
factory:
  _target_: hybridsa.planners.make.fixed_policy   # budgetless: no budget sweep
  policy:
    _target_: hybridsa.planners.baselines.mdp_baselines.DeterministicHumanPolicy
    _partial_: true     # called with model=<the planning model>
