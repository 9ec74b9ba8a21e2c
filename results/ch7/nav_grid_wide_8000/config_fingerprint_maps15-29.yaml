backend: auto
baselines:
  dahiya_whittle:
    belief: null
    factory:
      _target_: hybridsa.planners.make.fixed_policy
      policy:
        _partial_: true
        _target_: hybridsa.planners.baselines.whittle.WhittlePolicy
    name: dahiya_whittle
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
    _target_: hybridsa.domains.navigation.make_navigation_problem
    human:
      P_I:
      - 0.1
      - 1.0
      P_II:
      - 0.1
      - 1.0
      Q_II:
      - 0.1
      - 1.0
    kind: grid
    map_seed: 0
    max_steps: 400
    num_robots: 4
    robot:
      1:
      - 0.3
      - 0.6
      2:
      - 0.2
      - 0.5
    size: 5
  name: nav_grid_wide
eval:
  equal_total_time: false
  seed: 0
  seed_per_setting: true
experiment:
  name: ch7_nav_general_wide
  reference: null
planner:
  belief: null
  factory:
    _target_: hybridsa.planners.search.bidding.make_bidding_planner
    alpha: 0.99
    backend: ${backend}
    expected_rewards: true
    horizon: 1
    parallel: false
    rescue_value: posterior
    rollout: autonomy
    workers: 2
  name: bidding
  renamed_from: null
  settings:
    discount: null
    exploration: 5.0
    final: q
    max_depth: 50
    max_nodes: null
    reuse_tree: false
    root_chunk: 256
    seed: 0
    selection: ucb1
