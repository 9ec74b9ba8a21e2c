# bamcp_g_thesis.yaml with the prior-mean value leaf: the leaf is V* of the MDP at the prior-mean θ
# (hybridsa/planners/search/value_leaf.py), θ-free and the same for every belief. On the SeaGrid strait the
# goal-distance leaf times out (benchmarks/probes/ch5_strait_leaf_probe.py, docs/ch5.md).
defaults:
  - bamcp_g_thesis
  - _self_

factory:
  _target_: hybridsa.planners.search.value_leaf.mcts_value_leaf
  evaluator: null         # the factory builds the leaf (it needs the problem's prior)

name: bamcp_g_thesis_vleaf
