# @package _global_
# Beyond the seed: the skill-chain HP²-MDP family with N = 1..6 latent parameters; cost of HP²
# vs BAMCP-G / -PF at several M, equal wall time per decision. After the run:
# python eval/ch5_report.py scaling RUN_DIR writes scaling.md and scaling.png (cost of HP² vs the
# best M of each particle method, and the measured belief-update time per decision).
# Quick (default): 10 runs per point, 0.02 s per decision.
# Full protocol: eval.episodes=100 planner.budget=1.0
defaults:
  - /planner@baselines.theta_blind: theta_blind
  - /planner@baselines.clairvoyant: clairvoyant
  - /planner@baselines.bamcp_g: bamcp_g
  - /planner@baselines.bamcp_pf: bamcp_pf
  - override /domain: skill_chain
  - override /planner: hp2

experiment:
  name: ch5_scaling
  sweep:
    domain.factory.num_params: [1, 2, 3, 4, 5, 6]
    baselines.bamcp_g.belief.num_particles: [10, 100, 1000]
  plot: {x: num_params, logx: false, xlabel: "latent parameters N", ylabel: "mean return (= -cost)"}

eval:
  episodes: 10
  equal_total_time: true   # the real belief update counts against the next decision (the seed's timer)

planner:
  budget: 0.02

baselines:
  bamcp_pf:
    belief:
      num_particles: ${baselines.bamcp_g.belief.num_particles}
