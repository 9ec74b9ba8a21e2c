# @package _global_
# Seed Ch.4 Fig. 5 on the SIMULATED skill-game stand-in: models with p_m = 50% (and p_m = p_d, "same",
# for reference) on domains with p_d swept.
# Quick (default): 300 games per point, 1000 simulations per shot.
# Full:  python eval/evaluate.py experiment=ch4_skill_fig5 eval.episodes=1000 planner.budget=10000 \
#          'experiment.sweep={domain.factory.p_d:[0,10,20,30,40,50,60,70,80,90,100],domain.factory.p_m:[50,same]}'
defaults:
  - /planner@baselines.mdp: mdp
  - override /domain: skill_game
  - override /planner: pomcp_skill

experiment:
  name: ch4_skill_fig5
  sweep:
    domain.factory.p_d: [0, 25, 50, 75, 100]
    domain.factory.p_m: [50, same]
  plot: {x: p_d, logx: false, xlabel: "p_d (% skilled human in the domain)", ylabel: "mean pigs hit (+10 if all)",
         title: "Skill game stand-in, p_m = 50% vs p_m = p_d (seed Fig. 5)"}

eval:
  episodes: 300

planner:
  name: sosas_pomcp               # SO-SAS POMCP, labelled as in the committed episodes
  budget: 1000
