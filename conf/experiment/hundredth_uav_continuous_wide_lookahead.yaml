# @package _global_
# The 1/100 comparison on uav_continuous_wide (Ch.6 cont-MOMDP UAV, tiredness drift sigma = 0.3): the net's exact one-step
# lookahead (hybridsa/learn/lookahead.py; the cont-MOMDP's predictive is its row at the particle mean, each outcome's
# posterior the particle filter's update) against pure search at 10^4 simulations and at equal wall time.
#   python eval/evaluate.py experiment=hundredth_uav_continuous_wide_lookahead \
#     checkpoint=results/learned/hundredth/uav_continuous_wide_net.pt hydra.run.dir=RUN
defaults:
  - /planner@baselines.pure: pomcp
  - /planner@baselines.pure_time: pomcp
  - override /domain: uav_continuous_wide
  - override /planner: net_lookahead

experiment:
  name: hundredth_uav_continuous_wide_lookahead
  reference: null

eval:
  episodes: 500
  interleave: true

baselines:
  pure:
    name: pomcp_100x
    budget: 10000
    settings: {max_depth: 40, exploration: 300.0, selection: ucb1, final: q}
  pure_time:
    name: pomcp_time
    budget: [0.002, 0.005]
    settings: {max_depth: 40, exploration: 300.0, selection: ucb1, final: q}

# the committed net of this experiment (docs/learned/hundredth_beliefs.md); checkpoint=PATH replaces it
checkpoint: ${repo:results/learned/hundredth/uav_continuous_wide_net.pt}
