# @package _global_
# The simplex belief in an experiment: weather (conf/domain/weather.yaml), θ on the simplex, exact
# simplex Bernstein posterior (HP²) against the seed's particle baselines (M = 100, 500), with the θ-blind and
# clairvoyant rows; the same goal-distance leaf for every belief; equal total time.
#   python eval/evaluate.py experiment=ch5_weather hydra.run.dir=RUN && python eval/ch5_report.py field RUN
defaults:
  - /planner@baselines.theta_blind: theta_blind
  - /planner@baselines.theta_blind_best: theta_blind
  - /planner@baselines.clairvoyant: clairvoyant
  - /planner@baselines.bamcp_g_100: bamcp_g_thesis
  - /planner@baselines.bamcp_g_500: bamcp_g_thesis
  - /planner@baselines.bamcp_pf_100: bamcp_pf_thesis
  - /planner@baselines.bamcp_pf_500: bamcp_pf_thesis
  - override /domain: weather
  - override /planner: hp2

experiment:
  name: ch5_weather
  sweep: {}

eval:
  episodes: 100
  equal_total_time: true
  interleave: true

planner:
  budget: 0.02

baselines:
  theta_blind_best:
    name: theta_blind_best
    factory:
      mode: stationary
  bamcp_g_100: {name: bamcp_g_thesis_M100, belief: {num_particles: 100}}
  bamcp_g_500: {name: bamcp_g_thesis_M500, belief: {num_particles: 500}}
  bamcp_pf_100: {name: bamcp_pf_thesis_M100, belief: {num_particles: 100}}
  bamcp_pf_500: {name: bamcp_pf_thesis_M500, belief: {num_particles: 500}}
