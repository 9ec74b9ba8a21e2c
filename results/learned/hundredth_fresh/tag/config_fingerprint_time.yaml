backend: auto
baselines:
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
      exploration: 10.0
      final: q
      max_depth: 30
      max_nodes: null
      reuse_tree: true
      root_chunk: 256
      seed: 0
      selection: ucb1
checkpoint: results/standard_problems/guided_tag.pt
domain:
  factory:
    _target_: hybridsa.domains.tag.make_tag_problem
    discount: 0.95
    max_steps: 100
    move_away: 0.8
    robot_start: 0
  name: tag
eval:
  equal_total_time: false
  seed: 11
  seed_per_setting: false
experiment:
  name: guided_vs_pure
  reference: null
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
    exploration: 10.0
    final: visits
    max_depth: 30
    max_nodes: null
    reuse_tree: true
    root_chunk: 256
    seed: 0
    selection: puct
# sha256 of every checkpoint a row loads, per row (planner and swept setting)
checkpoint_sha256:
  pomcp_guided {}:
    planner.factory.checkpoint:
      path: /work/main/results/standard_problems/guided_tag.pt
      sha256: 5f4e3f4d4aa152272503bfc42e04740bda140997f2434149e63eace465450f32
