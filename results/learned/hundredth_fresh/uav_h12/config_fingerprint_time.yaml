backend: auto
baselines:
  pomcp:
    belief: null
    factory:
      _target_: hybridsa.planners.make.mcts
      backend: ${backend}
      evaluator:
        _target_: hybridsa.planners.search.evaluators.RandomRollout
    name: pomcp
    renamed_from: null
    settings:
      discount: null
      exploration: 100.0
      final: q
      max_depth: 12
      max_nodes: null
      reuse_tree: true
      root_chunk: 256
      seed: 0
      selection: ucb1
checkpoint: results/learned/uav_h12_pi_net.pt
domain:
  factory:
    _target_: hybridsa.types.truncate_problem
    horizon: 12
    problem:
      _target_: hybridsa.domains.uav.make_uav_problem
      n_f_d: 3.0
  name: uav_h12
eval:
  equal_total_time: false
  seed: 11
  seed_per_setting: false
experiment:
  name: guided_vs_pure
  reference: null
planner:
  belief: null
  factory:
    _target_: hybridsa.learn.guided.guided_mcts
    backend: ${backend}
    belief_at: node
    checkpoint: ${checkpoint}
    prior_mix: 0.1
    rollout_steps: 0
    root_prior: true
  name: pomcp_guided
  renamed_from: null
  settings:
    discount: null
    exploration: 100.0
    final: visits
    max_depth: 12
    max_nodes: null
    reuse_tree: true
    root_chunk: 256
    seed: 0
    selection: puct
# sha256 of every checkpoint a row loads, per row (planner and swept setting)
checkpoint_sha256:
  pomcp_guided {}:
    planner.factory.checkpoint:
      path: /work/main/results/learned/uav_h12_pi_net.pt
      sha256: add7941d07fb00ec45cc08f2d8c9a11a7f7b65b1b89bb92329bd501d9ff650e1
