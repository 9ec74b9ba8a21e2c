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
      root_prior: true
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
checkpoint: ${repo:results/learned/hundredth/uav_continuous_wide_net.pt}
domain:
  factory:
    _target_: hybridsa.domains.uav_continuous.make_uav_continuous_problem
    max_steps: 100
    n_m: same
    n_t: 5
    num_particles: 200
    num_waypoints: 4
    sigma: 0.3
  name: uav_continuous_wide
eval:
  equal_total_time: false
  seed: 12
  seed_per_setting: false
experiment:
  name: hundredth_uav_continuous_wide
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
    root_prior: true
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
      path: /work/main/results/learned/hundredth/uav_continuous_wide_net.pt
      sha256: 718aae9045bf3fb729c064dadd9e99fbb7976567813b679cf0b7e34e83d53409
  pomcp_guided_time {}:
    baselines.guided_time.factory.checkpoint:
      path: /work/main/results/learned/hundredth/uav_continuous_wide_net.pt
      sha256: 718aae9045bf3fb729c064dadd9e99fbb7976567813b679cf0b7e34e83d53409
