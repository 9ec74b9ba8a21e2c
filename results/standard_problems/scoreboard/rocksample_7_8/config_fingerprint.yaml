backend: auto
baselines:
  guided:
    belief: null
    factory:
      _target_: hybridsa.learn.guided.guided_mcts
      backend: ${backend}
      belief_at: node
      checkpoint: results/standard_problems/guided_rocksample_7_8.pt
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
  ppo:
    belief: null
    factory:
      _target_: hybridsa.envs.ppo.ppo_policy
      checkpoint: results/standard_problems/ppo_rocksample_7_8.pt
    name: ppo_rocksample_7_8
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
    _target_: hybridsa.planners.make.mcts
    backend: compiled
    evaluator:
      _target_: hybridsa.planners.search.evaluators.RandomRollout
      batched: false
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
# sha256 of every checkpoint a row loads, per row (planner and swept setting)
checkpoint_sha256:
  pomcp_guided {}:
    baselines.guided.factory.checkpoint:
      path: /work/runs_tree7/results/standard_problems/guided_rocksample_7_8.pt
      sha256: f3e8a1075ff147a82bd6ba6a602b5a2a2b00d9f03fcc574ac483830618e0c572
  ppo_rocksample_7_8 {}:
    baselines.ppo.factory.checkpoint:
      path: /work/runs_tree7/results/standard_problems/ppo_rocksample_7_8.pt
      sha256: c6a43fa218ed61df71ebbee748e3bae612ed924d9529f1392e005ceeae8304dd
