# POMCP on the UAV cont-MOMDP (thesis Ch.6): the MCTS engine on ContMOMDP(n = n_m) with root sampling from a
# particle filter whose transition is the same drift (weigh with θ_t, then drift: Algorithm 1's order).
# n_m: the model's average tasks to tiredness ("same" = the world's n_t); the model and the belief must agree.
# Random rollouts; returns are -240 .. -1000, so UCB1's c is of the order of their spread (300).
defaults:
  - planner_schema
  - _self_

name: cont_momdp
budget: 1000
settings:
  max_depth: 40
  exploration: 300.0
  selection: ucb1
  reuse_tree: true
  final: q
  root_chunk: 256
factory:
  _target_: hybridsa.planners.make.mcts
  backend: ${backend}     # eval.yaml: auto (compiled where the configuration lowers) | python | compiled
  model:
    _target_: hybridsa.domains.uav_continuous.cont_momdp_model
    _partial_: true
    n_m: same
belief:
  _target_: hybridsa.domains.uav_continuous.cont_momdp_belief
  n_m: same
  num_particles: 200
  jitter_var: 0.0
