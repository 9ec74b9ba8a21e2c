# @package _global_
# The 1/100 comparison on uav_continuous_wide6: guided search at 100 simulations against pure search at 10^4 (1/100), with the
# clairvoyant and θ-blind references at 10^4 (pure search from the world's true θ, and from the prior pushed
# through the drift alone; hybridsa/planners/baselines/drift_references.py) on the same seeds:
#   python eval/evaluate.py experiment=hundredth_uav_continuous_wide6_references \
#     checkpoint=results/learned/hundredth/uav_continuous_wide6_net.pt eval.seed=17 eval.episodes=2000 hydra.run.dir=RUN
defaults:
  - /planner@baselines.pure: pomcp
  - /planner@baselines.clairvoyant: drift_clairvoyant
  - /planner@baselines.blind: drift_clairvoyant
  - override /domain: uav_continuous_wide6
  - override /planner: pomcp_guided

experiment:
  name: hundredth_uav_continuous_wide6_references
  reference: null

eval:
  episodes: 2000
  interleave: true

planner:   # as hundredth_uav_continuous.yaml's guided row
  budget: 100
  settings: {max_depth: 40, exploration: 300.0, selection: puct, final: visits}
  factory: {belief_at: root}

baselines:
  pure:
    name: pomcp_100x
    budget: 10000
    settings: {max_depth: 40, exploration: 300.0, selection: ucb1, final: q}
  clairvoyant:
    name: drift_clairvoyant
    budget: 10000
  blind:
    name: drift_theta_blind
    budget: 10000
    factory: {mode: blind}

# the committed net of this experiment (docs/learned/hundredth_beliefs.md); checkpoint=PATH replaces it
checkpoint: ${repo:results/learned/hundredth/uav_continuous_wide6_net.pt}
