# Listen until the net count of growls on one side is two, then open the other door.
defaults:
  - planner_schema
  - _self_

name: listen_twice
factory:
  _target_: hybridsa.planners.make.fixed_policy   # budgetless: no budget sweep
  policy:
    _target_: hybridsa.domains.tiger.ListenTwicePolicy
    _partial_: true     # called with model=<the planning model>
    net: 2
