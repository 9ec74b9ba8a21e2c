backend: auto
baselines:
  det_human_mdp:
    belief: null
    factory:
      _target_: hybridsa.planners.make.fixed_policy
      policy:
        _partial_: true
        _target_: hybridsa.planners.baselines.mdp_baselines.DeterministicHumanPolicy
    name: det_human_mdp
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
  stoch_human_mdp:
    belief: null
    factory:
      _target_: hybridsa.planners.make.fixed_policy
      policy:
        _partial_: true
        _target_: hybridsa.planners.baselines.mdp_baselines.StochasticHumanPolicy
    name: stoch_human_mdp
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
    _target_: hybridsa.domains.uav.make_uav_problem
    max_steps: 100
    n_f_d: 3
    n_f_m: same
    num_waypoints: 4
  name: uav
eval:
  equal_total_time: false
  seed: 0
  seed_per_setting: false
experiment:
  name: ch4_uav_fig2
  reference: null
planner:
  belief: null
  factory:
    _target_: hybridsa.planners.make.mcts
    backend: ${backend}
    evaluator:
      _target_: hybridsa.planners.search.evaluators.RandomRollout
  name: sosas_pomcp
  renamed_from: null
  settings:
    discount: null
    exploration: 60.0
    final: q
    max_depth: 40
    max_nodes: null
    reuse_tree: true
    root_chunk: 256
    seed: 0
    selection: ucb1
