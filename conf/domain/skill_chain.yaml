# Synthetic HP²-MDP family for the Ch.5 scaling experiment (beyond the seed): 12 tasks, task k
# uses skill k mod N; human success linear in θ_i, robot success known; θ ~ U[0,1]^N.
defaults:
  - domain_schema
  - _self_

name: skill_chain
factory:
  _target_: hybridsa.domains.skill_chain.make_skill_chain_problem
  num_params: 2
  num_tasks: 12
  seed: 0
  max_steps: 60
  degree_cap: null
