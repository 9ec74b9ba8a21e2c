# POMCP on the skill-game SO-SAS: returns 0 .. 16 (pigs + bonus), five shots per game.
defaults:
  - planner_schema
  - _self_

name: sosas_pomcp
kind: mcts
budget: 1000
settings:
  max_depth: 5
  exploration: 8.0
  selection: ucb1
  reuse_tree: true
  final: q
evaluator:
  _target_: hybridsa.planners.evaluators.RandomRollout
