# @package _global_
# Seed Ch.5 Fig. 3: Grid5 mean cost vs the number of particles M for BAMCP-G and BAMCP-PF, with
# BAMCP on the exact HP² belief as the reference (it has no M: its line is flat up to noise; it
# is re-run at every M because the sweep applies to the whole config).
# Quick (default, a few minutes): 10 runs per point, 0.05 s per decision.
# Full protocol (seed): eval.episodes=100 planner.budget=20.0
#   'experiment.sweep={baselines.bamcp_g.belief.num_particles:[10,25,50,100,150,200,300,500]}'
defaults:
  - /planner@baselines.theta_blind: theta_blind
  - /planner@baselines.clairvoyant: clairvoyant
  - /planner@baselines.bamcp_g: bamcp_g
  - /planner@baselines.bamcp_pf: bamcp_pf
  - override /domain: grid5
  - override /planner: hp2

experiment:
  name: ch5_grid5
  sweep:
    baselines.bamcp_g.belief.num_particles: [10, 50, 100, 200, 500]
  plot: {x: num_particles, logx: true, xlabel: "particles M (BAMCP-G / -PF)", ylabel: "mean return (= -cost)"}

eval:
  episodes: 10
  equal_total_time: true   # the real belief update counts against the next decision (the seed's timer)

planner:
  budget: 0.05

baselines:
  bamcp_pf:
    belief:
      num_particles: ${baselines.bamcp_g.belief.num_particles}
