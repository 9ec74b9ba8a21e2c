# @package _global_
# Fig. 3 (Grid5-hard) at long budgets: HP² against the best M of each particle method, with the θ-blind (prior-mean
# and best stationary) and clairvoyant rows, equal total time, on seeds the choice of M never saw (eval.seed: 1, i.e.
# seeds 1,000,000 + i). The best M is the lowest mean cost at 0.2 s per decision on seeds 0-99
# (results/ch5/compiled_020/ch5_grid5_hard: BAMCP-G M = 500 at 13.47, BAMCP-PF M = 50 at 13.05), fixed before these runs.
#   python eval/evaluate.py experiment=ch5_grid5_hard_long planner.budget=1.5 eval.episodes=60 eval.workers=2 hydra.run.dir=RUN
#   (a float: seconds; planner.budget=5 would be 5 simulations)
#   python eval/evaluate.py experiment=ch5_grid5_hard_long planner.budget=5.0 eval.episodes=30 eval.workers=2 hydra.run.dir=RUN
#   python eval/ch5_report.py field RUN
defaults:
  - /planner@baselines.theta_blind: theta_blind
  - /planner@baselines.theta_blind_best: theta_blind
  - /planner@baselines.clairvoyant: clairvoyant
  - /planner@baselines.bamcp_g_best: bamcp_g_thesis_vleaf
  - /planner@baselines.bamcp_pf_best: bamcp_pf_thesis_vleaf
  - override /domain: grid5_hard
  - override /planner: hp2_vleaf

experiment:
  name: ch5_grid5_hard_long
  sweep: {}

eval:
  episodes: 60
  seed: 1                # fresh seeds: the best M was chosen on eval.seed 0
  equal_total_time: true
  interleave: true

planner:
  name: hp2               # Table 1's HP² row (hp2_vleaf.yaml), labelled as in the committed episodes
  budget: 1.5            # seconds per decision, search + root sampling + the previous belief update

baselines:
  theta_blind_best:
    name: theta_blind_best
    factory:
      mode: stationary     # the best θ-independent policy found (64 prior draws)
  bamcp_g_best:
    name: bamcp_g_thesis_M500
    belief: {num_particles: 500}
  bamcp_pf_best:
    name: bamcp_pf_thesis_M50
    belief: {num_particles: 50}
