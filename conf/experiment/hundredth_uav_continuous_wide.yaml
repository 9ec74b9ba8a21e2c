# @package _global_
# The 1/100 comparison on uav_continuous_wide (Ch.6 UAV, tiredness drift sigma = 0.3: the variant where inferring the tiredness
# is worth something, docs/learned/hundredth_beliefs.md): guided search (frozen-belief net leaf, compiled) at 100
# simulations against pure search at 100x that, and both at equal wall time (2 and 5 ms per decision).
#   python train/train.py domain=uav_continuous_wide trainer.iterations=30 trainer.targets=selfplay trainer.belief_at=root \
#     trainer.search.max_depth=40 trainer.search.exploration=300.0 hydra.run.dir=TRAIN   (docs/learned/hundredth_beliefs.md has the full command)
#   python eval/evaluate.py experiment=hundredth_uav_continuous_wide checkpoint=TRAIN/checkpoint.pt hydra.run.dir=RUN
defaults:
  - hundredth_uav_continuous
  - override /domain: uav_continuous_wide

experiment:
  name: hundredth_uav_continuous_wide

baselines:
  pure_time:
    budget: [0.002, 0.005]
  guided_time:
    budget: [0.002, 0.005]

# the committed net of this experiment (docs/learned/hundredth_beliefs.md); checkpoint=PATH replaces it
checkpoint: ${repo:results/learned/hundredth/uav_continuous_wide_net.pt}
