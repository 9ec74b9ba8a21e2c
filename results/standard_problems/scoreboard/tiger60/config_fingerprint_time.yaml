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
      exploration: 50.0
      final: q
      max_depth: 20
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
      exploration: 50.0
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
    _target_: hybridsa.domains.tiger.make_tiger_problem
    accuracy: 0.85
    discount: 0.95
    max_steps: 60
    variant: reset
  name: tiger_60
eval:
  equal_total_time: false
  seed: 0
  seed_per_setting: false
experiment:
  name: scoreboard_tiger60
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
    exploration: 50.0
    final: q
    max_depth: 20
    max_nodes: null
    reuse_tree: true
    root_chunk: 256
    seed: 0
    selection: ucb1
