# The joint HPP-MDP baseline (thesis Ch.7 §6.1.2): BAMCP (the one engine) on the K-robot joint model,
# root samples from the exact shared PolynomialBelief, random rollouts to the end of the tasks.
defaults:
  - pomcp
  - _self_

name: joint_bamcp
budget: null            # follow the main planner's budget (equal time per decision)
settings:
  max_depth: 10
  exploration: 1.0      # about the reward range of one step (task rewards 0.1 .. 1)
