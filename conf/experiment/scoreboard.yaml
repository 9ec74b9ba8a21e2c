# @package _global_
# The scoreboard of docs/standard_problems.md on one standard problem, every row through this harness (episodes
# with their seeds, resumable): POMCP at 100 / 1,000 / 10,000 simulations, POMCP at equal wall time on both engines,
# and a random policy. The per-problem files add their rows (guided net, PPO, exact):
#   python eval/evaluate.py experiment=scoreboard_tag eval.workers=2 hydra.run.dir=RUN
#   (scoreboard_tiger60, scoreboard_rocksample_7_8, scoreboard_rocksample_11_11 likewise)
#   python -m hybridsa.experiments.published_table --write      # the table, from RUN's episodes once committed
# The equal-time rows depend on the machine's load: run them on a quiet machine, as a run of their own if need be
# (results/standard_problems/scoreboard/<domain>/episodes_time.csv.gz; the table reads every episodes*.csv.gz there).
# POMCP here is the engine's plain form (exact categorical belief, root sampling, UCB1, tree reuse, sequential
# random rollouts), not the published one with knowledge levels: that is experiment=standard_published.
defaults:
  - /planner@baselines.pomcp_time: pomcp
  - /planner@baselines.pomcp_python_time: pomcp
  - /planner@baselines.random: random
  - override /planner: pomcp
  - override /domain: tag

experiment:
  name: scoreboard
  plot: {x: budget, logx: true, xlabel: "simulations per decision", ylabel: "mean discounted return"}

eval:
  episodes: 100          # seeds 0 .. 99 for every row (common random numbers)
  interleave: true       # seed by seed, so the timed rows share the machine's load

planner:
  budget: [100, 1000, 10000]
  settings: &search
    max_depth: 30
    exploration: 10.0    # rewards span [-10, 10] (Tag, RockSample)
  factory: &plain
    backend: compiled
    evaluator:
      _target_: hybridsa.planners.search.evaluators.RandomRollout
      batched: false     # the batched rollouts cache per (s, x, depth), which rarely recurs here

baselines:
  pomcp_time:            # equal wall time per decision, compiled engine
    name: pomcp_time
    budget: 0.05
    settings: *search
    factory: *plain
  pomcp_python_time:     # the same seconds on the Python engine
    name: pomcp_python_time
    budget: 0.05
    settings: *search
    factory:
      backend: python
      evaluator:
        _target_: hybridsa.planners.search.evaluators.RandomRollout
        batched: false
