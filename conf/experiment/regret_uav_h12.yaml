# @package _global_
# The regret study (experiment=regret) on the uav_h12 instance; see regret.yaml for the protocol.
defaults:
  - regret
  - override /domain: uav_h12

planner:
  settings:
    max_depth: 12
    exploration: 100.0
