# @package _global_
# Seed Ch.4 Fig. 3: robustness. Policies built with n_f^m = 7 on domains n_f^d = 1..13, plus
# SO-SAS (and, for reference, the deterministic MDP) with the correct model (n_f_m=same) as the lower bound.
# Quick (default): 200 episodes per point, 1000 simulations per decision.
# Full:  python eval/evaluate.py experiment=ch4_uav_fig3 eval.episodes=2000 planner.budget=10000
#        (seed: 2000 runs, 3e6 trials; ours 1e4, ~4 h on 2 cores)
defaults:
  - /planner@baselines.det_human_mdp: det_human_mdp
  - override /domain: uav
  - override /planner: pomcp_uav

experiment:
  name: ch4_uav_fig3
  sweep:
    domain.factory.n_f_d: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13]
    domain.factory.n_f_m: [7, same]
  plot: {x: n_f_d, logx: false, xlabel: "n_f^d (domain)", ylabel: "mean return = -petrol",
         title: "UAV, model n_f^m = 7 vs correct (seed Fig. 3)"}

eval:
  episodes: 200

planner:
  name: sosas_pomcp               # SO-SAS POMCP, labelled as in the committed episodes
  budget: 1000
