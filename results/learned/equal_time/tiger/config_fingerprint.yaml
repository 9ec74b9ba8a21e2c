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
      exploration: 200.0
      final: q
      max_depth: 10
      max_nodes: null
      reuse_tree: true
      root_chunk: 256
      seed: 0
      selection: ucb1
checkpoint: /work/runs/train_tiger/checkpoint.pt
domain:
  factory:
    _target_: hybridsa.domains.tiger.make_tiger_problem
    accuracy: 0.85
    discount: 0.95
    max_steps: 10
    variant: reset
  name: tiger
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
    exploration: 20.0
    final: visits
    max_depth: 10
    max_nodes: null
    reuse_tree: true
    root_chunk: 256
    seed: 0
    selection: puct
# sha256 of every checkpoint a row loads, per row (planner and swept setting)
checkpoint_sha256:
  pomcp_guided {}:
    planner.factory.checkpoint:
      path: /work/runs/train_tiger/checkpoint.pt
      sha256: 1f4e9c9cf5a01e8ef149f84a79f7c78c0fe8b0d7d92bc52bcfbd268a59e54e67
