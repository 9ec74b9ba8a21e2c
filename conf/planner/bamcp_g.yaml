# BAMCP-G (Guez et al. 2014; seed Ch.5): M particles drawn once from the prior, Bayes-reweighted
# (seed eq. 2). Identical to bamcp.yaml except `name` and `belief`.
# on_deprivation: reinvigorate -- if every particle has zero likelihood the belief redraws M
# particles from the prior (counted in `reinvigorations`) instead of aborting the run.
defaults:
  - planner_schema
  - _self_

name: bamcp_g
kind: mcts
budget: null            # follow the main planner's budgets (equal wall time)
settings:
  max_depth: 40
  exploration: 5.0
  selection: ucb1
  reuse_tree: true
  final: q
  root_chunk: 256
evaluator:
  _target_: hybridsa.planners.goal_distance.GoalDistance
belief:
  _target_: hybridsa.models.hppmdp.particle_belief
  kind: weighted
  num_particles: 100
  on_deprivation: reinvigorate
