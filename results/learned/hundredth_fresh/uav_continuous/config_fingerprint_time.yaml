backend: auto
baselines:
  guided_time:
    belief: null
    factory:
      _target_: hybridsa.learn.guided.guided_mcts
      backend: ${backend}
      belief_at: root
      checkpoint: ${checkpoint}
      prior_mix: 0.1
      rollout_steps: 0
      root_prior: false
    name: pomcp_guided_time
    renamed_from: null
    settings:
      discount: null
      exploration: 300.0
      final: visits
      max_depth: 40
      max_nodes: null
      reuse_tree: true
      root_chunk: 256
      seed: 0
      selection: puct
  pure_time:
    belief: null
    factory:
      _target_: hybridsa.planners.make.mcts
      backend: ${backend}
      evaluator:
        _target_: hybridsa.planners.search.evaluators.RandomRollout
    name: pomcp_time
    renamed_from: null
    settings:
      discount: null
      exploration: 300.0
      final: q
      max_depth: 40
      max_nodes: null
      reuse_tree: true
      root_chunk: 256
      seed: 0
      selection: ucb1
checkpoint: ${repo:results/learned/hundredth/uav_continuous_net.pt}
domain:
  factory:
    _target_: hybridsa.domains.uav_continuous.make_uav_continuous_problem
    max_steps: 100
    n_m: same
    n_t: 5
    num_particles: 200
    num_waypoints: 4
    sigma: 0.1
  name: uav_continuous
eval:
  equal_total_time: false
  seed: 11
  seed_per_setting: false
experiment:
  name: hundredth_uav_continuous
  reference: null
planner:
  belief: null
  factory:
    _target_: hybridsa.learn.guided.guided_mcts
    backend: ${backend}
    belief_at: root
    checkpoint: ${checkpoint}
    prior_mix: 0.1
    rollout_steps: 0
    root_prior: false
  name: pomcp_guided
  renamed_from: null
  settings:
    discount: null
    exploration: 300.0
    final: visits
    max_depth: 40
    max_nodes: null
    reuse_tree: true
    root_chunk: 256
    seed: 0
    selection: puct
# sha256 of every checkpoint a row loads, per row (planner and swept setting)
checkpoint_sha256:
  pomcp_guided {}:
    planner.factory.checkpoint:
      path: /work/main/results/learned/hundredth/uav_continuous_net.pt
      sha256: c9ca7481ba1bd53e5f38f61b78755080610b14324aa5a687ec9606ff32cd212d
  pomcp_guided_time {}:
    baselines.guided_time.factory.checkpoint:
      path: /work/main/results/learned/hundredth/uav_continuous_net.pt
      sha256: c9ca7481ba1bd53e5f38f61b78755080610b14324aa5a687ec9606ff32cd212d
