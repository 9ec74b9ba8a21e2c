backend: auto
baselines:
  bamcp_g_best:
    belief:
      _target_: hybridsa.models.hppmdp.particle_belief
      kind: weighted
      num_particles: 200
      on_deprivation: keep
    factory:
      _target_: hybridsa.planners.search.value_leaf.mcts_value_leaf
      backend: ${backend}
      evaluator: null
    name: bamcp_g_seed_M200
    settings:
      discount: null
      exploration: 2.0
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
      num_particles: 400
      on_deprivation: keep
    factory:
      _target_: hybridsa.planners.search.value_leaf.mcts_value_leaf
      backend: ${backend}
      evaluator: null
    name: bamcp_pf_seed_M400
    settings:
      discount: null
      exploration: 2.0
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
checkpoint: outputs/train/${domain.name}/checkpoint.pt
domain:
  factory:
    U0: 0.8
    V0: 2.0
    _target_: hybridsa.domains.seagrid.make_seagrid_field_problem
    degree_cap: 12
    failure_cost: 75.0
    field: strait
    half_gap: 1
    max_steps: 75
    probe: 0.5
    reduce_method: positive
    sigma_c: 1.0
    sigma_x: 1.2
    sigma_y: 2.5
    x_pass: 0
    x_strait: 8
    y_reef: 6
  name: seagrid_strait
eval:
  equal_total_time: true
  seed: 1
  seed_per_setting: false
experiment:
  name: ch5_seagrid_strait_long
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
    exploration: 2.0
    final: q
    max_depth: 40
    max_nodes: null
    reuse_tree: true
    root_chunk: 256
    seed: 0
    selection: ucb1
