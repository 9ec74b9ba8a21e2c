# Feng et al.'s Deterministic Human MDP: profile observable, tired after exactly n_f^m human tasks.
defaults:
  - planner_schema
  - _self_

name: det_human_mdp
kind: policy
policy:
  _target_: hybridsa.planners.mdp_baselines.DeterministicHumanPolicy
