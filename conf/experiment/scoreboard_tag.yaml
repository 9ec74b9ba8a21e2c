# @package _global_
# The scoreboard on Tag (scoreboard.yaml's rows), with the guided net and the PPO actor:
#   python eval/evaluate.py experiment=scoreboard_tag eval.workers=2 hydra.run.dir=RUN
defaults:
  - scoreboard
  - /planner@baselines.guided: pomcp_guided
  - /planner@baselines.ppo: ppo_tag
  - override /domain: tag

experiment:
  name: scoreboard_tag

baselines:
  guided:                # the value head as leaf, the policy head as PUCT prior (train/train.py, then
    budget: [100, 1000]  # benchmarks/peers/export_guided.py); the search's depth and constant
    settings: {max_depth: 30, exploration: 10.0, selection: puct, final: visits}
    factory:
      checkpoint: results/standard_problems/guided_tag.pt
