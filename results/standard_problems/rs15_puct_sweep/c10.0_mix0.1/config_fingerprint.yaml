backend: auto
baselines: {}
checkpoint: results/standard_problems/guided_rocksample_15_15.pt
domain:
  factory:
    _target_: hybridsa.domains.rocksample.make_rocksample_problem
    discount: 0.95
    half_efficiency: 20.0
    k: 15
    max_steps: 100
    'n': 15
  name: rocksample_15_15
eval:
  equal_total_time: false
  seed: 1000
  seed_per_setting: false
experiment:
  name: guided_vs_pure
  reference: null
planner:
  belief: null
  factory:
    _target_: hybridsa.learn.guided.guided_mcts
    backend: ${backend}
    belief_at: root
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
    max_depth: 90
    max_nodes: null
    reuse_tree: true
    root_chunk: 256
    seed: 0
    selection: puct
# sha256 of every checkpoint a row loads, per row (planner and swept setting)
checkpoint_sha256:
  pomcp_guided {}:
    planner.factory.checkpoint:
      path: /work/runs_tree8/results/standard_problems/guided_rocksample_15_15.pt
      sha256: 6eca1571888bce512a3cb1911f5dabebce59302834172aec0c9b20536453f135
