backend: auto
baselines:
  mdp:
    belief: null
    factory:
      _target_: hybridsa.planners.make.fixed_policy
      policy:
        _partial_: true
        _target_: hybridsa.planners.baselines.mdp_baselines.MixedHumanMDPPolicy
    name: mdp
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
    _target_: hybridsa.domains.skill_game.make_skill_game_problem
    games: 150
    p_d: 50
    p_m: same
    seed: 0
    world: simulator
  name: skill_game
eval:
  equal_total_time: false
  seed: 0
  seed_per_setting: false
experiment:
  name: ch4_skill_fig5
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
    exploration: 8.0
    final: q
    max_depth: 5
    max_nodes: null
    reuse_tree: true
    root_chunk: 256
    seed: 0
    selection: ucb1
