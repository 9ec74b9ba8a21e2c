# Listen until the net count of growls on one side is two, then open the other door.
defaults:
  - planner_schema
  - _self_

name: listen_twice
kind: policy
policy:
  _target_: hybridsa.domains.tiger.ListenTwicePolicy
  net: 2
