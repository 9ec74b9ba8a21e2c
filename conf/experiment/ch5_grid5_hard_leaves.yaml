# @package _global_
# ch5_grid5_hard.yaml with two more HP² rows on the same seeds: the sampled-θ leaf (V*_θ of each simulation's own MDP,
# conf/planner/hp2_theta_leaf.yaml) and the θ-free leaf at depth 75 (the step limit) instead of 40: does a leaf
# that knows θ, or more depth, let a planner collect what learning θ is worth? Run at 0.05 s and 0.2 s per decision:
#   python eval/evaluate.py experiment=ch5_grid5_hard_leaves planner.budget=0.05 eval.workers=2 hydra.run.dir=RUN
#   python eval/ch5_report.py field RUN
defaults:
  - ch5_grid5_hard
  - /planner@baselines.hp2_theta_leaf: hp2_theta_leaf
  - /planner@baselines.hp2_depth75: hp2_vleaf
  - _self_

experiment:
  name: ch5_grid5_hard_leaves

baselines:
  hp2_theta_leaf:
    name: hp2_theta_leaf
    budget: null        # the main planner's (planner.budget)
    settings: {exploration: 5.0}
  hp2_depth75:
    name: hp2_depth75
    budget: null
    settings: {exploration: 5.0, max_depth: 75}
