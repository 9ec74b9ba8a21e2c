# BAMCP on the UAV BA-MOMDP (thesis Ch.6 Def. 7): tiredness discretised to 0, 1/3, 2/3, 1; unknown level
# dynamics with Dirichlet counts from a uniform prior; the joint (θ̃, φ) belief of Algorithm 1 keeps the
# top_k most probable hypotheses. Same engine settings as cont_momdp.yaml.
defaults:
  - planner_schema
  - _self_

name: ba_momdp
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
    _target_: hybridsa.domains.uav_continuous.make_uav_ba_momdp
    _partial_: true
    levels: [0.0, 0.3333333333333333, 0.6666666666666666, 1.0]
    top_k: 100
    prior: 1.0
belief:
  _target_: hybridsa.domains.uav_continuous.ba_momdp_belief
  levels: [0.0, 0.3333333333333333, 0.6666666666666666, 1.0]
  top_k: 100
  prior: 1.0
