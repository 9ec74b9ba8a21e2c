# @package _global_
# The regret study (experiment=regret) on the seq_1x6 instance; see regret.yaml for the protocol.
defaults:
  - regret
  - override /domain: seq_1x6

planner:
  settings:
    max_depth: 6
    exploration: 0.5
