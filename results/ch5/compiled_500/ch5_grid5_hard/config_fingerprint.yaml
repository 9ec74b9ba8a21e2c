backend: auto
baselines:
  bamcp_g_best:
    belief:
      _target_: hybridsa.models.hppmdp.particle_belief
      kind: weighted
      num_particles: 500
      on_deprivation: keep
    factory:
      _target_: hybridsa.planners.search.value_leaf.mcts_value_leaf
      backend: ${backend}
      evaluator: null
    name: bamcp_g_seed_M500
    settings:
      discount: null
      exploration: 5.0
      final: q
      max_depth: 40
      max_nodes: null
      reuse_tree: true
      root_chunk: 256
      seed: 0
      selection: ucb1
  bamcp_pf_best:
    belief:
      _target_: hybridsa.models.hppmdp.particle_belief
      jitter: 0.01
      jitter_scale: var
      kind: filter
      num_particles: 50
      on_deprivation: keep
    factory:
      _target_: hybridsa.planners.search.value_leaf.mcts_value_leaf
      backend: ${backend}
      evaluator: null
    name: bamcp_pf_seed_M50
    settings:
      discount: null
      exploration: 5.0
      final: q
      max_depth: 40
      max_nodes: null
      reuse_tree: true
      root_chunk: 256
      seed: 0
      selection: ucb1
  clairvoyant:
    belief: null
    factory:
      _target_: hybridsa.planners.baselines.theta_baselines.clairvoyant_planner
    name: clairvoyant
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
  theta_blind:
    belief: null
    factory:
      _target_: hybridsa.planners.baselines.theta_baselines.theta_blind_planner
      mode: prior_mean
      num_draws: 64
    name: theta_blind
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
  theta_blind_best:
    belief: null
    factory:
      _target_: hybridsa.planners.baselines.theta_baselines.theta_blind_planner
      mode: stationary
      num_draws: 64
    name: theta_blind_best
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
    _target_: hybridsa.domains.grid5.make_grid5_hard_problem
    degree_cap: null
    max_steps: 100
  name: grid5_hard
eval:
  equal_total_time: true
  seed: 1
  seed_per_setting: false
experiment:
  name: ch5_grid5_hard_long
  reference: null
planner:
  belief: null
  factory:
    _target_: hybridsa.planners.search.value_leaf.mcts_value_leaf
    backend: ${backend}
    evaluator: null
  name: hp2
  settings:
    discount: null
    exploration: 5.0
    final: q
    max_depth: 40
    max_nodes: null
    reuse_tree: true
    root_chunk: 256
    seed: 0
    selection: ucb1
