# @package _global_
# Seed Ch.5 Fig. 3 on Grid5's hard layout, where learning θ is worth 45 % of the clairvoyant
# cost (benchmarks/results/ch5_value_of_learning.json): θ-blind and clairvoyant rows, HP² and the seed's
# BAMCP-G / BAMCP-PF (conf/planner/bamcp_*_seed.yaml) at M = 10 ... 500 as separate baselines (HP² runs
# once; every row shares the seeds), the same θ-free prior-mean value leaf for every belief (*_vleaf.yaml),
# equal total time.
#   python eval/evaluate.py experiment=ch5_grid5_hard hydra.run.dir=RUN && python eval/ch5_report.py grid5 RUN
defaults:
  - /planner@baselines.theta_blind: theta_blind
  - /planner@baselines.theta_blind_best: theta_blind
  - /planner@baselines.clairvoyant: clairvoyant
  - /planner@baselines.bamcp_g_10: bamcp_g_thesis_vleaf
  - /planner@baselines.bamcp_g_50: bamcp_g_thesis_vleaf
  - /planner@baselines.bamcp_g_100: bamcp_g_thesis_vleaf
  - /planner@baselines.bamcp_g_200: bamcp_g_thesis_vleaf
  - /planner@baselines.bamcp_g_500: bamcp_g_thesis_vleaf
  - /planner@baselines.bamcp_pf_10: bamcp_pf_thesis_vleaf
  - /planner@baselines.bamcp_pf_50: bamcp_pf_thesis_vleaf
  - /planner@baselines.bamcp_pf_100: bamcp_pf_thesis_vleaf
  - /planner@baselines.bamcp_pf_200: bamcp_pf_thesis_vleaf
  - /planner@baselines.bamcp_pf_500: bamcp_pf_thesis_vleaf
  - override /domain: grid5_hard
  - override /planner: hp2_vleaf

experiment:
  name: ch5_grid5_hard
  sweep: {}

eval:
  episodes: 100
  equal_total_time: true
  interleave: true       # seed by seed: every row meets the same machine load (seconds budgets)

planner:
  name: hp2               # Table 1's HP² row (hp2_vleaf.yaml), labelled as in the committed episodes
  budget: 0.05           # seconds per decision, search + root sampling + the previous belief update

baselines:
  theta_blind_best:
    name: theta_blind_best
    factory:
      mode: stationary     # the best θ-independent policy found (64 prior draws)
  bamcp_g_10:
    name: bamcp_g_thesis_M10
    belief: {num_particles: 10}
  bamcp_g_50:
    name: bamcp_g_thesis_M50
    belief: {num_particles: 50}
  bamcp_g_100:
    name: bamcp_g_thesis_M100
    belief: {num_particles: 100}
  bamcp_g_200:
    name: bamcp_g_thesis_M200
    belief: {num_particles: 200}
  bamcp_g_500:
    name: bamcp_g_thesis_M500
    belief: {num_particles: 500}
  bamcp_pf_10:
    name: bamcp_pf_thesis_M10
    belief: {num_particles: 10}
  bamcp_pf_50:
    name: bamcp_pf_thesis_M50
    belief: {num_particles: 50}
  bamcp_pf_100:
    name: bamcp_pf_thesis_M100
    belief: {num_particles: 100}
  bamcp_pf_200:
    name: bamcp_pf_thesis_M200
    belief: {num_particles: 200}
  bamcp_pf_500:
    name: bamcp_pf_thesis_M500
    belief: {num_particles: 500}
