# Seed Ch.7 §6.2.1 generalised navigation: a 5 x 5 grid, k robots in the cardinal directions,
# every edge type I / II with probability 1/2, random start and goal. map_seed picks the map.
defaults:
  - domain_schema
  - _self_

name: nav_grid
factory:
  _target_: hybridsa.domains.navigation.make_navigation_problem
  kind: grid
  num_robots: 4
  size: 5
  map_seed: 0
  max_steps: 150
