backend: auto
baselines:
  guided:
    belief: null
    factory:
      _target_: hybridsa.learn.guided.guided_mcts
      backend: ${backend}
      belief_at: node
      checkpoint: results/standard_problems/guided_tag.pt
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
      checkpoint: results/standard_problems/ppo_tag.pt
    name: ppo_tag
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
    _target_: hybridsa.domains.tag.make_tag_problem
    discount: 0.95
    max_steps: 100
    move_away: 0.8
    robot_start: 0
  name: tag
eval:
  equal_total_time: false
  seed: 0
  seed_per_setting: false
experiment:
  name: scoreboard_tag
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
      path: /work/runs_tree7/results/standard_problems/guided_tag.pt
      sha256: 5f4e3f4d4aa152272503bfc42e04740bda140997f2434149e63eace465450f32
  ppo_tag {}:
    baselines.ppo.factory.checkpoint:
      path: /work/runs_tree7/results/standard_problems/ppo_tag.pt
      sha256: 3938498fbed7d82a98bbc27d6ecb7e744cad21e32044945c9a1322f9678f2d13
