# Fixed-path navigation as nav_fixed_hard (weak robots), with the widest human range: P_H^I,
# P_H^II and Q_H linear in θ from 0.1 to 1.0, so the worst humans almost never succeed and the
# prior mean (0.55) is far from most of them. Part of the three-range study in docs/ch7.md.
defaults:
  - nav_fixed_hard
  - _self_

name: nav_fixed_wide
factory:
  human: {P_I: [0.1, 1.0], P_II: [0.1, 1.0], Q_II: [0.1, 1.0]}
