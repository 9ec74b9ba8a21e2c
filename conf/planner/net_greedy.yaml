# The trained network's policy head alone, greedy (no search).
defaults:
  - planner_schema
  - _self_

name: net_greedy
kind: policy
policy:
  _target_: hybridsa.learn.guided.NetGreedyPolicy
  checkpoint: outputs/train/${domain.name}/checkpoint.pt
