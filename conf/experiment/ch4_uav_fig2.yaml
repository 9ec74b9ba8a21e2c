# @package _global_
# Seed Ch.4 Fig. 2: correct model (n_f^m = n_f^d), SO-SAS (POMCP) vs the two MDP baselines, n_f swept.
# Quick (default): 500 episodes per point, 1000 simulations per decision (a few minutes here).
# Full:  python eval/evaluate.py experiment=ch4_uav_fig2 eval.episodes=2000 planner.budget=10000 \
#          planner.settings.max_depth=12 eval.workers=2
#        (seed: 2000 runs per point, 3e6 POMCP trials per decision; ours 1e4, ~1 h on 2 cores)
defaults:
  - /planner@baselines.det_human_mdp: det_human_mdp
  - /planner@baselines.stoch_human_mdp: stoch_human_mdp
  - override /domain: uav
  - override /planner: pomcp_uav

experiment:
  name: ch4_uav_fig2
  sweep:
    domain.factory.n_f_d: [1, 2, 3, 5, 7, 10, 13]
  plot: {x: n_f_d, logx: false, xlabel: "n_f (model = domain)", ylabel: "mean return = -petrol",
         title: "UAV, correct model (seed Fig. 2)"}

eval:
  episodes: 500

planner:
  name: sosas_pomcp               # SO-SAS POMCP, labelled as in the committed episodes
  budget: 1000
