backend: auto
baselines:
  pomcp_python_time:
    belief: null
    factory:
      _target_: hybridsa.planners.make.mcts
      backend: python
      evaluator:
        _target_: hybridsa.planners.search.evaluators.RandomRollout
        batched: false
    name: pomcp_python_time
    renamed_from: null
    settings:
      discount: null
      exploration: 10.0
      final: q
      max_depth: 30
      max_nodes: null
      reuse_tree: true
      root_chunk: 256
      seed: 0
      selection: ucb1
  pomcp_time:
    belief: null
    factory:
      _target_: hybridsa.planners.make.mcts
      backend: compiled
      evaluator:
        _target_: hybridsa.planners.search.evaluators.RandomRollout
        batched: false
    name: pomcp_time
    renamed_from: null
    settings:
      discount: null
      exploration: 10.0
      final: q
      max_depth: 30
      max_nodes: null
      reuse_tree: true
      root_chunk: 256
      seed: 0
      selection: ucb1
checkpoint: outputs/train/${domain.name}/checkpoint.pt
domain:
  factory:
    _target_: hybridsa.domains.rocksample.make_rocksample_problem
    discount: 0.95
    half_efficiency: 20.0
    k: 8
    max_steps: 100
    'n': 7
  name: rocksample_7_8
eval:
  equal_total_time: false
  seed: 0
  seed_per_setting: false
experiment:
  name: scoreboard_rocksample_7_8
  reference: null
planner:
  belief: null
  factory:
    _target_: hybridsa.planners.make.fixed_policy
    policy:
      _partial_: true
      _target_: hybridsa.planners.baselines.policies.RandomPolicy
  name: random
  renamed_from: null
  settings:
    discount: null
    exploration: 10.0
    final: q
    max_depth: 30
    max_nodes: null
    reuse_tree: true
    root_chunk: 256
    seed: 0
    selection: ucb1
