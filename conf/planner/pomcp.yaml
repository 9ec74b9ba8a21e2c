# POMCP: the MCTS engine with root sampling from the exact belief and random rollouts.
# Every planner config builds the same way: factory._target_(problem, seed, settings, **kwargs).
defaults:
  - planner_schema
  - _self_

name: pomcp
budget: 1000            # int: simulations per decision; float: seconds; list: a sweep
settings:
  max_depth: 20
  exploration: 1.0
  selection: ucb1
  reuse_tree: true
  final: q
factory:
  _target_: hybridsa.planners.make.mcts
  backend: ${backend}     # eval.yaml: auto (compiled where the configuration lowers) | python | compiled
  evaluator:
    _target_: hybridsa.planners.search.evaluators.RandomRollout
