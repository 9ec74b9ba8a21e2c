# @package _global_
# Seed Ch.5 Table 1: SeaGrid failure rate and mean cost ± s.e. for HP² and BAMCP-G / -PF with
# M = 100..500. After the run: python eval/ch5_report.py seagrid RUN_DIR writes table.md beside
# summary.json (ours vs the seed's numbers).
# Quick (default): 10 runs per point, 0.05 s per decision.
# Full protocol (seed): eval.episodes=100 planner.budget=90.0
defaults:
  - /planner@baselines.theta_blind: theta_blind
  - /planner@baselines.clairvoyant: clairvoyant
  - /planner@baselines.bamcp_g: bamcp_g
  - /planner@baselines.bamcp_pf: bamcp_pf
  - override /domain: seagrid
  - override /planner: hp2

experiment:
  name: ch5_seagrid
  sweep:
    baselines.bamcp_g.belief.num_particles: [100, 200, 300, 400, 500]
  plot: {x: num_particles, logx: false, xlabel: "particles M (BAMCP-G / -PF)", ylabel: "mean return (= -cost)"}

eval:
  episodes: 10
  equal_total_time: true   # the real belief update counts against the next decision (the seed's timer)

planner:
  budget: 0.05

baselines:
  bamcp_pf:
    belief:
      num_particles: ${baselines.bamcp_g.belief.num_particles}
