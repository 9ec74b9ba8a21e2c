# @package _global_
# Seed Ch.4 Fig. 4 on the SIMULATED skill-game stand-in: p_m = p_d from 0 to 100%.
# Quick (default): 300 games per point, 1000 simulations per shot, p_d in steps of 25.
# Full:  python eval/evaluate.py experiment=ch4_skill_fig4 eval.episodes=1000 planner.budget=10000 \
#          'experiment.sweep={domain.factory.p_d:[0,10,20,30,40,50,60,70,80,90,100]}'
#        (seed: 3e5 trials, games per point not stated; ours 1e4)
defaults:
  - /planner@baselines.mdp: mdp
  - override /domain: skill_game
  - override /planner: pomcp_skill

experiment:
  name: ch4_skill_fig4
  sweep:
    domain.factory.p_d: [0, 25, 50, 75, 100]
  plot: {x: p_d, logx: false, xlabel: "p_d = p_m (% skilled human)", ylabel: "mean pigs hit (+10 if all)",
         title: "Skill game stand-in, p_m = p_d (seed Fig. 4)"}

eval:
  episodes: 300

planner:
  name: sosas_pomcp               # SO-SAS POMCP, labelled as in the committed episodes
  budget: 1000
