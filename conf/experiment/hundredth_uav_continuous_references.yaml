# @package _global_
# The 1/100 comparison, Ch.6 uav_continuous: how much room the domain leaves for any belief over θ, on the seeds of
# hundredth_uav_continuous.yaml (eval.seed=0): pure search at 10^4 simulations from the clairvoyant root belief
# (the world's true θ at each decision) and from the θ-blind one (the average drift, no learning).
#   python eval/evaluate.py experiment=hundredth_uav_continuous_references hydra.run.dir=RUN
defaults:
  - /planner@baselines.blind: drift_clairvoyant
  - override /domain: uav_continuous
  - override /planner: drift_clairvoyant

experiment:
  name: hundredth_uav_continuous_references
  reference: null

eval:
  episodes: 500
  interleave: true

planner:
  name: drift_clairvoyant
  budget: 10000

baselines:
  blind:
    name: drift_theta_blind
    budget: 10000
    factory: {mode: blind}
