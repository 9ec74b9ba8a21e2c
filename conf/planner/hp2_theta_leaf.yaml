# hp2.yaml (HP²: BAMCP on the exact belief) with the sampled-θ leaf: V*_θ(s) of each simulation's own root-sampled
# MDP, solved on a grid of θ once per model and interpolated (hybridsa/planners/search/theta_leaf.py). The θ-free leaves
# (hp2_vleaf.yaml) give every simulation the prior-mean value; this one tells the search what knowing θ is worth.
defaults:
  - hp2
  - _self_

name: hp2_theta_leaf
factory:
  _target_: hybridsa.planners.search.theta_leaf.mcts_theta_leaf
  evaluator: null         # the factory builds the leaf (it needs the problem's model)
  points_per_axis: 9
