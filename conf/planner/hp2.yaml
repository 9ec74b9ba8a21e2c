# BAMCP with the exact closed-form belief (HP²-MDP, thesis Ch.5): the MCTS engine with root
# sampling from the problem's PolynomialBelief (its degree cap is a domain setting).
# bamcp_g / bamcp_pf inherit this file and change only `name`, `budget` and `belief`.
defaults:
  - planner_schema
  - _self_

name: hp2
budget: 0.05            # float: seconds per decision (equal wall time for every belief, as the thesis)
settings:
  max_depth: 40
  exploration: 5.0      # about the spread of the costs-to-go seen in one search
  selection: ucb1
  reuse_tree: true
  final: q
  root_chunk: 256
factory:
  _target_: hybridsa.planners.make.mcts
  backend: ${backend}     # eval.yaml: auto (compiled where the configuration lowers) | python | compiled
  evaluator:
    _target_: hybridsa.planners.search.goal_distance.GoalDistance   # same θ-free leaf heuristic for all three
belief: null            # null: the problem's exact prior (PolynomialBelief)
