# Seed Ch.7 §6.2.1 fixed-path navigation: 4 robots, 8 segments each (type I / II at random),
# one human with θ = (θ_I, θ_II) ~ U[0, 1]^2 hidden. map_seed picks the random map.
defaults:
  - domain_schema
  - _self_

name: nav_fixed
factory:
  _target_: hybridsa.domains.navigation.make_navigation_problem
  kind: fixed
  num_robots: 4
  segments: 8
  map_seed: 0
  max_steps: 150
