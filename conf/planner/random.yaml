defaults:
  - planner_schema
  - _self_

name: random
kind: policy
policy:
  _target_: hybridsa.planners.policies.RandomPolicy
