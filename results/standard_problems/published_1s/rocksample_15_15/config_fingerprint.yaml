backend: auto
baselines:
  random:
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
      exploration: 1.0
      final: q
      max_depth: 20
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
    k: 15
    max_steps: 100
    'n': 15
  name: rocksample_15_15
eval:
  equal_total_time: false
  seed: 0
  seed_per_setting: false
experiment:
  name: standard_published
  reference: null
planner:
  belief: null
  factory:
    _target_: hybridsa.planners.make.mcts
    auto_exploration: true
    backend: ${backend}
    evaluator:
      _target_: hybridsa.planners.search.evaluators.RandomRollout
      batched: false
    knowledge:
      _partial_: true
      _target_: hybridsa.domains.knowledge.published_knowledge
      prior_count: 10
      prior_value: null
      rollout: preferred
      tree: preferred
  name: pomcp_published
  renamed_from: null
  settings:
    discount: null
    exploration: 20.0
    final: q
    max_depth: 90
    max_nodes: null
    reuse_tree: true
    root_chunk: 256
    seed: 0
    selection: ucb1
