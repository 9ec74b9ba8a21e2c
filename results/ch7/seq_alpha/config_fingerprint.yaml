backend: auto
baselines:
  joint_bamcp:
    belief: null
    factory:
      _target_: hybridsa.planners.make.mcts
      backend: ${backend}
      evaluator:
        _target_: hybridsa.planners.search.evaluators.RandomRollout
    name: joint_bamcp
    renamed_from: null
    settings:
      discount: null
      exploration: 1.0
      final: q
      max_depth: 10
      max_nodes: null
      reuse_tree: true
      root_chunk: 256
      seed: 0
      selection: ucb1
checkpoint: outputs/train/${domain.name}/checkpoint.pt
domain:
  factory:
    _target_: hybridsa.domains.sequential_tasks.make_sequential_problem
    num_robots: 2
    num_tasks: 10
  name: seq_2x10
eval:
  equal_total_time: false
  seed: 0
  seed_per_setting: false
experiment:
  name: ch7_seq_alpha
  reference: null
planner:
  belief: null
  factory:
    _target_: hybridsa.planners.search.bidding.make_bidding_planner
    alpha: 0.5
    backend: ${backend}
    expected_rewards: true
    horizon: 2
    parallel: false
    rollout: autonomy
    workers: 2
  name: bidding
  renamed_from: null
  settings:
    discount: null
    exploration: 0.5
    final: q
    max_depth: 50
    max_nodes: null
    reuse_tree: false
    root_chunk: 256
    seed: 0
    selection: ucb1
