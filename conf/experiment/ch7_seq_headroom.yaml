# @package _global_
# The headroom of Ch.7's sequential-task row (findings F11, "bidding matches the joint HPP-MDP"): the joint
# HPP-MDP searched at 10² and at 10⁴ simulations per decision, on the seeds of the α sweep (ch7_seq_alpha, eval.seed
# 0), beside bidding at α = 0.5 and 0.02 s per decision. F11's equality margin is 2 % of joint@10⁴ − joint@10²; the
# control, joint@10² against joint@10⁴, must fail against the same margin.
#   python eval/evaluate.py experiment=ch7_seq_headroom eval.workers=2 hydra.run.dir=RUN
defaults:
  - /planner@baselines.joint_100: joint_bamcp
  - /planner@baselines.joint_10000: joint_bamcp
  - override /domain: seq_2x10
  - override /planner: bidding_seq

experiment:
  name: ch7_seq_headroom
  sweep: {}

eval:
  episodes: 60

planner:
  name: bidding
  budget: 0.02
  factory: {alpha: 0.5}

baselines:
  joint_100: {name: joint_bamcp_100, budget: 100}
  joint_10000: {name: joint_bamcp_10000, budget: 10000}
