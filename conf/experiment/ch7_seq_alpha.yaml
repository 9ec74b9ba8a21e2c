# @package _global_
# Seed Ch.7 Fig. 3: sequential tasks (2 robots x 10 tasks), total reward vs alpha for the bidding
# system (horizon 2) and the joint HPP-MDP solved by BAMCP, both at the same time per decision.
# The joint baseline does not depend on alpha: it is rerun at every alpha point (a band of estimates).
# Quick (default): 0.02 s per decision, 60 episodes per point, alpha in steps of 0.1 (~6 min on 2 cores).
# Full:  python eval/evaluate.py experiment=ch7_seq_alpha eval.episodes=1000 planner.budget=1.0
#        (seed: 2 min per bid, joint 150,000 trials per decision, i.e. 10.5 min)
defaults:
  - /planner@baselines.joint_bamcp: joint_bamcp
  - override /domain: seq_2x10
  - override /planner: bidding_seq

experiment:
  name: ch7_seq_alpha
  sweep:
    planner.factory.alpha: [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]
  plot: {x: alpha, logx: false, xlabel: "alpha (variance-bonus weight, eq. 7)", ylabel: "mean total reward",
         title: "Sequential tasks, 2 robots x 10 tasks (seed Fig. 3)"}

eval:
  episodes: 60

planner:
  name: bidding               # the bidding row, labelled as in the committed episodes
  budget: 0.02
