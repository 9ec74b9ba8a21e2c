# Grid5 where θ matters (issue #17): the seed's slip pattern stretched to [0, 1]; value of
# learning θ ~40 % of the clairvoyant cost (benchmarks/chapters/ch5_value_of_learning.py) vs ~10 % for grid5.
defaults:
  - domain_schema
  - _self_

name: grid5_hard
factory:
  _target_: hybridsa.domains.grid5.make_grid5_hard_problem
  max_steps: 100
  degree_cap: null
