backend: auto
baselines:
  exact:
    belief: null
    factory:
      _target_: hybridsa.planners.make.exact
      max_entries: 2000000
    name: exact
    renamed_from: null
    settings:
      discount: null
      exploration: 1.0
      final: q
      max_depth: 20
      max_nodes: null
      reuse_tree: true
      root_chunk: 256
      seed: 0
      selection: ucb1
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
      exploration: 0.5
      final: q
      max_depth: 3
      max_nodes: null
      reuse_tree: true
      root_chunk: 256
      seed: 0
      selection: ucb1
checkpoint: /work/runs/train_seq_2x3/checkpoint.pt
domain:
  factory:
    _target_: hybridsa.domains.sequential_tasks.make_sequential_problem
    num_robots: 2
    num_tasks: 3
  name: seq_2x3
eval:
  equal_total_time: false
  seed: 0
  seed_per_setting: false
experiment:
  name: guided_vs_pure_time
  reference: exact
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
    exploration: 0.5
    final: visits
    max_depth: 3
    max_nodes: null
    reuse_tree: true
    root_chunk: 256
    seed: 0
    selection: puct
# sha256 of every checkpoint a row loads, per row (planner and swept setting)
checkpoint_sha256:
  pomcp_guided {}:
    planner.factory.checkpoint:
      path: /work/runs/train_seq_2x3/checkpoint.pt
      sha256: 62843505925b435f6d600c9894632101c9d9ae463fc009e85e73faee2074dee5
