# Dahiya et al.'s allocation (thesis Ch.7 §6.2.2): offline Whittle indices from each robot's MDP with
# the human's success probabilities taken as known (the prior mean); highest positive index gets the human.
defaults:
  - planner_schema
  - _self_

name: dahiya_whittle
factory:
  _target_: hybridsa.planners.make.fixed_policy   # budgetless: no budget sweep
  policy:
    _target_: hybridsa.planners.baselines.whittle.WhittlePolicy
    _partial_: true     # called with model=<the planning model>
