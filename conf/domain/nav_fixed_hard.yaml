# Fixed-path navigation (seed Ch.7 §6.2.1) in the regime of the seed's returns (about -130 .. -200
# per robot): weak robots (success U[0.3, 0.6] on type-I and U[0.2, 0.5] on type-II segments, so
# they fail often and the one human is the bottleneck) and a wide human range (P_H^I, P_H^II and
# Q_H linear in θ from 0.3 to 1.0), so a poor human is much worse than the prior mean says.
# The seed gives neither range ("a continuous range"); nav_fixed keeps our first, milder choice.
defaults:
  - nav_fixed
  - _self_

name: nav_fixed_hard
factory:
  max_steps: 400
  human: {P_I: [0.3, 1.0], P_II: [0.3, 1.0], Q_II: [0.3, 1.0]}
  robot: {1: [0.3, 0.6], 2: [0.2, 0.5]}
