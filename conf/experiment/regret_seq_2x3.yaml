# @package _global_
# The regret study (experiment=regret) on the seq_2x3 instance; see regret.yaml for the protocol.
defaults:
  - regret
  - override /domain: seq_2x3

planner:
  settings:
    max_depth: 3
    exploration: 0.5
