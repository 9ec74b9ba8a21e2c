# @package _global_
# The 1/100 comparison, Ch.6: does a cont-MOMDP UAV leave room for planning effort or for inferring θ? Four rows on one set of
# seeds: pure search at 10^4 and at 100 simulations, and pure search at 10^4 from the clairvoyant and from the
# θ-blind root belief (hybridsa/planners/baselines/drift_references.py). Run it on a variant with overrides, for example
#   python eval/evaluate.py experiment=hundredth_uav_continuous_room domain.factory.sigma=0.3 hydra.run.dir=RUN
# (sigma, the spread of the tiredness drift, is not given by the seed: 0.1 is our default).
defaults:
  - /planner@baselines.blind: drift_clairvoyant
  - /planner@baselines.pure: pomcp
  - /planner@baselines.pure_same: pomcp
  - override /domain: uav_continuous
  - override /planner: drift_clairvoyant

experiment:
  name: hundredth_uav_continuous_room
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
  pure:
    name: pomcp_100x
    budget: 10000
    settings: {max_depth: 40, exploration: 300.0, selection: ucb1, final: q}
  pure_same:
    name: pomcp_same
    budget: 100
    settings: {max_depth: 40, exploration: 300.0, selection: ucb1, final: q}
