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
  guided:
    belief: null
    factory:
      _target_: hybridsa.learn.guided.guided_mcts
      backend: ${backend}
      belief_at: node
      checkpoint: results/standard_problems/guided_tiger60.pt
      prior_mix: 0.1
      rollout_steps: 0
      root_prior: true
    name: pomcp_guided
    renamed_from: null
    settings:
      discount: null
      exploration: 50.0
      final: visits
      max_depth: 20
      max_nodes: null
      reuse_tree: true
      root_chunk: 256
      seed: 0
      selection: puct
  ppo:
    belief: null
    factory:
      _target_: hybridsa.envs.ppo.ppo_policy
      checkpoint: results/standard_problems/ppo_tiger60.pt
    name: ppo_tiger60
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
    _target_: hybridsa.planners.make.mcts
    backend: compiled
    evaluator:
      _target_: hybridsa.planners.search.evaluators.RandomRollout
      batched: false
  name: pomcp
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
# sha256 of every checkpoint a row loads, per row (planner and swept setting)
checkpoint_sha256:
  pomcp_guided {}:
    baselines.guided.factory.checkpoint:
      path: /work/runs_tree7/results/standard_problems/guided_tiger60.pt
      sha256: f26d9930709ef1865db7f7718e15a797b268d7af95beb9abe1ecd4b909f21c75
  ppo_tiger60 {}:
    baselines.ppo.factory.checkpoint:
      path: /work/runs_tree7/results/standard_problems/ppo_tiger60.pt
      sha256: 1add9a5c2caea235e2adb99ebb70c9c70f2f27b0b955cc6a24b138d200f31f27
