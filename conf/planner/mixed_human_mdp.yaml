# Skill game "MDP policy" (seed section 5.2): one human model pooled from p_m% skilled data.
defaults:
  - planner_schema
  - _self_

name: mdp
kind: policy
policy:
  _target_: hybridsa.planners.mdp_baselines.MixedHumanMDPPolicy
