# @package _global_
# The scoreboard on RockSample(7,8) (scoreboard.yaml's rows), with the guided net and the PPO actor:
#   python eval/evaluate.py experiment=scoreboard_rocksample_7_8 eval.workers=2 hydra.run.dir=RUN
defaults:
  - scoreboard
  - /planner@baselines.guided: pomcp_guided
  - /planner@baselines.ppo: ppo_rocksample_7_8
  - override /domain: rocksample_7_8

experiment:
  name: scoreboard_rocksample_7_8

baselines:
  guided:
    budget: [100, 1000]
    settings: {max_depth: 30, exploration: 10.0, selection: puct, final: visits}
    factory:
      checkpoint: results/standard_problems/guided_rocksample_7_8.pt
