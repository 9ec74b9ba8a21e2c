# A small MLP trunk with a value head and a policy head (sized for a 2-core CPU).
defaults:
  - net_schema
  - _self_

hidden: 64
layers: 2
activation: relu
