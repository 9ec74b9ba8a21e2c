# POMCP on the UAV SO-SAS: exact categorical belief, random rollouts. Returns are petrol costs of
# about -200 .. -400, so the UCB1 constant is of the order of one move (60); depth covers a mission.
defaults:
  - planner_schema
  - _self_

name: sosas_pomcp
kind: mcts
budget: 1000
settings:
  max_depth: 40
  exploration: 60.0
  selection: ucb1
  reuse_tree: true
  final: q
evaluator:
  _target_: hybridsa.planners.evaluators.RandomRollout
