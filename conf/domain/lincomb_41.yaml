# Seed Ch.4 §4.1: the true human is 0.625·MC1 + 0.375·MC2 (fails 0.4; MC1 0.1, MC2 0.9), as a
# simplex HP²-MDP with a uniform prior. The SO-SAS of the same system (belief over {MC1, MC2},
# which collapses) is hybridsa.domains.sa_mixture.lincomb_sosas; benchmarks/chapters/ch5_lincomb_41.py
# compares them exactly.
defaults:
  - domain_schema
  - _self_

name: lincomb_41
factory:
  _target_: hybridsa.domains.sa_mixture.make_lincomb_problem
  num_tasks: 6
  robot_cost: 2.0
  fail_penalty: 2.0
  max_steps: null
  true_theta: [0.625, 0.375]
