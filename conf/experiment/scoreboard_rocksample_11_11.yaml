# @package _global_
# The scoreboard on RockSample(11,11) (scoreboard.yaml's rows; no net is trained for it):
#   python eval/evaluate.py experiment=scoreboard_rocksample_11_11 eval.workers=2 hydra.run.dir=RUN
defaults:
  - scoreboard
  - override /domain: rocksample_11_11

experiment:
  name: scoreboard_rocksample_11_11
