backend: auto
baselines:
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
      exploration: 1.0
      final: q
      max_depth: 10
      max_nodes: null
      reuse_tree: true
      root_chunk: 256
      seed: 0
      selection: ucb1
checkpoint: results/learned/hundredth/seq_3x10_vroot_net.pt
domain:
  factory:
    _target_: hybridsa.domains.sequential_tasks.make_sequential_problem
    num_robots: 3
    num_tasks: 10
  name: seq_3x10
eval:
  equal_total_time: false
  seed: 11
  seed_per_setting: false
experiment:
  name: hundredth_seq_3x10_lookahead
  reference: null
planner:
  belief: null
  factory:
    _target_: hybridsa.learn.lookahead.net_lookahead
    checkpoint: ${checkpoint}
    depth: 1
  name: net_lookahead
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
# sha256 of every checkpoint a row loads, per row (planner and swept setting)
checkpoint_sha256:
  net_lookahead {}:
    planner.factory.checkpoint:
      path: /work/main/results/learned/hundredth/seq_3x10_vroot_net.pt
      sha256: 04fb3c8ec33059ec1e0477cff7e79e2da69b36333f7e5d1c10006151d83a58a0
