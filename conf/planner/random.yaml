defaults:
  - planner_schema
  - _self_

name: random
factory:
  _target_: hybridsa.planners.make.fixed_policy   # budgetless: no budget sweep
  policy:
    _target_: hybridsa.planners.baselines.policies.RandomPolicy
    _partial_: true     # called with model=<the planning model>
