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
      exploration: 5.0
      final: visits
      max_depth: 18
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
      exploration: 5.0
      final: q
      max_depth: 18
      max_nodes: null
      reuse_tree: true
      root_chunk: 256
      seed: 0
      selection: ucb1
checkpoint: ${repo:results/learned/hundredth/sa_simplex_net.pt}
domain:
  factory:
    _target_: hybridsa.domains.sa_mixture.make_sa_simplex_problem
    fail_penalty: 2.0
    human_cost: 1.0
    human_success:
    - - 0.95
      - 0.95
    - - 0.4
      - 0.9
    - - 0.9
      - 0.4
    max_steps: null
    robot_cost: 2.0
    robot_success:
    - 0.9
    - 0.9
    task_types:
    - 0
    - 1
    - 0
    - 1
    - 0
    - 1
  name: sa_simplex
eval:
  equal_total_time: false
  seed: 11
  seed_per_setting: false
experiment:
  name: hundredth_sa_simplex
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
    exploration: 5.0
    final: visits
    max_depth: 18
    max_nodes: null
    reuse_tree: true
    root_chunk: 256
    seed: 0
    selection: puct
# sha256 of every checkpoint a row loads, per row (planner and swept setting)
checkpoint_sha256:
  pomcp_guided {}:
    planner.factory.checkpoint:
      path: /work/main/results/learned/hundredth/sa_simplex_net.pt
      sha256: 222b670599d7a39c2f8006aed48eb0b5d63f70cbaccd3df3cb50a338a18f64af
  pomcp_guided_time {}:
    baselines.guided_time.factory.checkpoint:
      path: /work/main/results/learned/hundredth/sa_simplex_net.pt
      sha256: 222b670599d7a39c2f8006aed48eb0b5d63f70cbaccd3df3cb50a338a18f64af
