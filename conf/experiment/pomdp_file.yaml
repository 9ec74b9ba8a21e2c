# @package _global_
# POMCP on your own .pomdp file (compiled where it lowers: backend=auto), against a random policy, QMDP and the exact
# Bayes-optimal policy where the file is small enough:
#   python eval/evaluate.py experiment=pomdp_file domain.factory.path=FILE [eval.episodes=N]
# Size guards (a row that fails its guard is skipped with the reason, printed and in summary.json "skipped"):
#   exact: at most 16 states, at most 20 decisions (domain.factory.max_steps), and a belief tree of at most
#          200,000 entries (tried once before the episodes);
#   qmdp:  Q tables of 8 x horizon x states x actions bytes within 1 GiB (qmdp's max_bytes).
# Set planner.settings.exploration to about your file's reward range (10 suits rewards within [-10, 10]).
defaults:
  - /planner@baselines.random: random
  - /planner@baselines.qmdp: qmdp
  - /planner@baselines.exact: exact
  - override /domain: pomdp_file
  - override /planner: pomcp

experiment:
  name: pomdp_file
  plot: {x: budget, logx: true, xlabel: "simulations per decision", ylabel: "mean discounted return"}

eval:
  episodes: 20

planner:
  budget: [100, 1000]
  settings:
    max_depth: 30
    exploration: 10.0
  factory:
    # sequential rollouts: the batched ones cache per (s, x, depth) key, which rarely recurs in a file of many
    # states (conf/experiment/standard.yaml)
    evaluator:
      _target_: hybridsa.planners.search.evaluators.RandomRollout
      batched: false

baselines:
  exact:
    factory:
      max_entries: 200000
      max_states: 16
      max_horizon: 20
