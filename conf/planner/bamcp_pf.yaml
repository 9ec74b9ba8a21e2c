# BAMCP-PF (seed Ch.5): M particles, reweighted, low-variance (systematic) resampling after
# every update and N(0, 0.01) jitter, clipped to the box. Identical to bamcp.yaml except `name`
# and `belief`. on_deprivation: reinvigorate (see bamcp_g.yaml).
defaults:
  - planner_schema
  - _self_

name: bamcp_pf
kind: mcts
budget: null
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
  kind: filter
  num_particles: 100
  jitter_var: 0.01
  on_deprivation: reinvigorate
