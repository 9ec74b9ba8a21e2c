# @package _global_
# POMCP at the published level (knowledge levels, c = reward range, horizon 90; conf/planner/pomcp_published.yaml)
# against the `standard` experiment's POMCP row (no knowledge, depth 30, c = 10) and a random policy, all at
# Silver & Veness's 1 s per decision:
#   python eval/evaluate.py experiment=standard_published domain=rocksample_7_8
#   python eval/evaluate.py experiment=standard_published domain=tag eval.episodes=20
# Published POMCP (Table 1, 1 s per step): RockSample(7, 8) 20.71 +- 0.21, (11, 11) 20.01 +- 0.23,
# (15, 15) 15.32 +- 0.28 (docs cite the secondary transcripts).
defaults:
  - /planner@baselines.pomcp_standard: pomcp
  - /planner@baselines.random: random
  - override /planner: pomcp_published
  - override /domain: rocksample_7_8

experiment:
  name: standard_published
  plot: {x: budget, logx: false, xlabel: "seconds per decision", ylabel: "mean discounted return"}

eval:
  episodes: 10

planner:
  budget: 1.0

baselines:
  pomcp_standard:      # conf/experiment/standard.yaml's POMCP row, at the same seconds budget
    budget: 1.0
    settings:
      max_depth: 30
      exploration: 10.0
    factory:
      evaluator:
        _target_: hybridsa.planners.search.evaluators.RandomRollout
        batched: false
