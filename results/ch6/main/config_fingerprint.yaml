backend: auto
baselines:
  ba_momdp:
    belief:
      _target_: hybridsa.domains.uav_continuous.ba_momdp_belief
      levels:
      - 0.0
      - 0.3333333333333333
      - 0.6666666666666666
      - 1.0
      prior: 1.0
      top_k: 100
    factory:
      _target_: hybridsa.planners.make.mcts
      backend: ${backend}
      model:
        _partial_: true
        _target_: hybridsa.domains.uav_continuous.make_uav_ba_momdp
        levels:
        - 0.0
        - 0.3333333333333333
        - 0.6666666666666666
        - 1.0
        prior: 1.0
        top_k: 100
    name: ba_momdp
    renamed_from: null
    settings:
      discount: null
      exploration: 300.0
      final: q
      max_depth: 40
      max_nodes: null
      reuse_tree: true
      root_chunk: 256
      seed: 0
      selection: ucb1
  cont_n2:
    belief:
      _target_: hybridsa.domains.uav_continuous.cont_momdp_belief
      jitter_var: 0.0
      n_m: 2
      num_particles: 200
    factory:
      _target_: hybridsa.planners.make.mcts
      backend: ${backend}
      model:
        _partial_: true
        _target_: hybridsa.domains.uav_continuous.cont_momdp_model
        n_m: 2
    name: cont_momdp_n2
    renamed_from: null
    settings:
      discount: null
      exploration: 300.0
      final: q
      max_depth: 40
      max_nodes: null
      reuse_tree: true
      root_chunk: 256
      seed: 0
      selection: ucb1
  cont_n9:
    belief:
      _target_: hybridsa.domains.uav_continuous.cont_momdp_belief
      jitter_var: 0.0
      n_m: 9
      num_particles: 200
    factory:
      _target_: hybridsa.planners.make.mcts
      backend: ${backend}
      model:
        _partial_: true
        _target_: hybridsa.domains.uav_continuous.cont_momdp_model
        n_m: 9
    name: cont_momdp_n9
    renamed_from: null
    settings:
      discount: null
      exploration: 300.0
      final: q
      max_depth: 40
      max_nodes: null
      reuse_tree: true
      root_chunk: 256
      seed: 0
      selection: ucb1
checkpoint: outputs/train/${domain.name}/checkpoint.pt
domain:
  factory:
    _target_: hybridsa.domains.uav_continuous.make_uav_continuous_problem
    max_steps: 100
    n_m: same
    n_t: 5
    num_particles: 200
    num_waypoints: 4
    sigma: 0.1
  name: uav_continuous
eval:
  equal_total_time: false
  seed: 0
  seed_per_setting: false
experiment:
  name: ch6_uav
  reference: null
planner:
  belief:
    _target_: hybridsa.domains.uav_continuous.cont_momdp_belief
    jitter_var: 0.0
    n_m: same
    num_particles: 200
  factory:
    _target_: hybridsa.planners.make.mcts
    backend: ${backend}
    model:
      _partial_: true
      _target_: hybridsa.domains.uav_continuous.cont_momdp_model
      n_m: same
  name: cont_momdp_nt
  renamed_from: null
  settings:
    discount: null
    exploration: 300.0
    final: q
    max_depth: 40
    max_nodes: null
    reuse_tree: true
    root_chunk: 256
    seed: 0
    selection: ucb1
