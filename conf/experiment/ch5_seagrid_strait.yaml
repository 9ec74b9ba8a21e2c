# @package _global_
# Seed Table 1 on the strait field: θ-blind and clairvoyant rows first, then HP² (BAMCP on the
# exact polynomial belief) and the seed's particle baselines BAMCP-G (no reinvigoration) and BAMCP-PF
# (systematic resampling, jitter N(0, 0.01) read as a variance) at M = 100 ... 500. Every planner gets the
# same θ-free leaf, V* of the prior-mean-θ MDP (conf/planner/*_vleaf.yaml), and c = 2: the goal-distance
# leaf and random rollouts time out here (benchmarks/results/ch5_strait_leaf_probe.json). The particle settings
# are separate baselines, not a sweep, so HP² runs once on the seeds every row shares (common random numbers:
# paired intervals by seed); eval.interleave runs them seed by seed (the same machine load for every row).
# Equal total time: the real belief update is charged to the next decision (eval.equal_total_time).
# The best θ-blind (stationary) policy is not a row here: finding it costs minutes of CPU on this field; its
# exact cost over 200 prior draws is in benchmarks/results/ch5_value_of_learning.json.
#   python eval/evaluate.py experiment=ch5_seagrid_strait eval.workers=2 hydra.run.dir=RUN
#   python eval/ch5_report.py field RUN
defaults:
  - /planner@baselines.theta_blind: theta_blind
  - /planner@baselines.clairvoyant: clairvoyant
  - /planner@baselines.bamcp_g_100: bamcp_g_thesis_vleaf
  - /planner@baselines.bamcp_g_200: bamcp_g_thesis_vleaf
  - /planner@baselines.bamcp_g_300: bamcp_g_thesis_vleaf
  - /planner@baselines.bamcp_g_400: bamcp_g_thesis_vleaf
  - /planner@baselines.bamcp_g_500: bamcp_g_thesis_vleaf
  - /planner@baselines.bamcp_pf_100: bamcp_pf_thesis_vleaf
  - /planner@baselines.bamcp_pf_200: bamcp_pf_thesis_vleaf
  - /planner@baselines.bamcp_pf_300: bamcp_pf_thesis_vleaf
  - /planner@baselines.bamcp_pf_400: bamcp_pf_thesis_vleaf
  - /planner@baselines.bamcp_pf_500: bamcp_pf_thesis_vleaf
  - override /domain: seagrid_strait
  - override /planner: hp2_vleaf

experiment:
  name: ch5_seagrid_strait
  sweep: {}

eval:
  episodes: 100
  equal_total_time: true
  interleave: true

planner:
  name: hp2               # Table 1's HP² row (hp2_vleaf.yaml), labelled as in the committed episodes
  budget: 0.05           # seconds per decision: search + root sampling + the previous belief update
  settings:
    exploration: 2.0     # UCB1 c, the same for every planner (leaf probe)

baselines:
  bamcp_g_100:
    name: bamcp_g_thesis_M100
    settings: {exploration: 2.0}
    belief: {num_particles: 100}
  bamcp_g_200:
    name: bamcp_g_thesis_M200
    settings: {exploration: 2.0}
    belief: {num_particles: 200}
  bamcp_g_300:
    name: bamcp_g_thesis_M300
    settings: {exploration: 2.0}
    belief: {num_particles: 300}
  bamcp_g_400:
    name: bamcp_g_thesis_M400
    settings: {exploration: 2.0}
    belief: {num_particles: 400}
  bamcp_g_500:
    name: bamcp_g_thesis_M500
    settings: {exploration: 2.0}
    belief: {num_particles: 500}
  bamcp_pf_100:
    name: bamcp_pf_thesis_M100
    settings: {exploration: 2.0}
    belief: {num_particles: 100}
  bamcp_pf_200:
    name: bamcp_pf_thesis_M200
    settings: {exploration: 2.0}
    belief: {num_particles: 200}
  bamcp_pf_300:
    name: bamcp_pf_thesis_M300
    settings: {exploration: 2.0}
    belief: {num_particles: 300}
  bamcp_pf_400:
    name: bamcp_pf_thesis_M400
    settings: {exploration: 2.0}
    belief: {num_particles: 400}
  bamcp_pf_500:
    name: bamcp_pf_thesis_M500
    settings: {exploration: 2.0}
    belief: {num_particles: 500}
