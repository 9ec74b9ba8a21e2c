# @package _global_
# The scoreboard on continuing Tiger with 60 decisions (scoreboard.yaml's rows at Tiger's depth, constant and time
# budget), with the guided net, the PPO actor and the exact Bayes-optimal policy (its reachable beliefs are few):
#   python eval/evaluate.py experiment=scoreboard_tiger60 eval.workers=2 hydra.run.dir=RUN
defaults:
  - scoreboard
  - /planner@baselines.guided: pomcp_guided
  - /planner@baselines.ppo: ppo_tiger60
  - /planner@baselines.exact: exact
  - override /domain: tiger_60

experiment:
  name: scoreboard_tiger60

planner:
  settings: {max_depth: 20, exploration: 50.0}   # rewards span [-100, 10]

baselines:
  pomcp_time:
    budget: 0.01
    settings: {max_depth: 20, exploration: 50.0}
  pomcp_python_time:
    budget: 0.01
    settings: {max_depth: 20, exploration: 50.0}
  guided:
    budget: [100, 1000]
    settings: {max_depth: 20, exploration: 50.0, selection: puct, final: visits}
    factory:
      checkpoint: results/standard_problems/guided_tiger60.pt
