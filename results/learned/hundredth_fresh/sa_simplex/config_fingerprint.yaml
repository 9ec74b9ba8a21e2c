backend: auto
baselines:
  pure:
    belief: null
    factory:
      _target_: hybridsa.planners.factory.mcts
      backend: ${backend}
      evaluator:
        _target_: hybridsa.planners.evaluators.RandomRollout
    name: pomcp_100x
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
  pure_same:
    belief: null
    factory:
      _target_: hybridsa.planners.factory.mcts
      backend: ${backend}
      evaluator:
        _target_: hybridsa.planners.evaluators.RandomRollout
    name: pomcp_same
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
checkpoint: ${repo:docs/learned/hundredth/sa_simplex_net.pt}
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
      path: /work/runs_tree2/docs/learned/hundredth/sa_simplex_net.pt
      sha256: 222b670599d7a39c2f8006aed48eb0b5d63f70cbaccd3df3cb50a338a18f64af
