defaults:
  - domain_schema
  - _self_

# RockSample(15, 15), Smith & Simmons 2004 (HSVI): sensor half-efficiency distance 20, discount 0.95.
# Rock layout and start (0, 9): DESPOT.jl's init_15_15 (the Julia port of DESPOT's RockSample), because Silver &
# Veness's POMCP source has no fixed 15x15 layout (it draws the rocks from libc rand seeded 0) and RockSample.jl
# (BetaZero.jl's) draws them with Julia's RNG (hybridsa/domains/rocksample.py, STANDARD).
# 2^15 rock masks: rows per (s, x, a) would number 148M, so it lowers to bit rows (7,910 rows per (s, a) and the
# rock bit they read; hybridsa/models/lowered.py) and plans on the compiled engine.
name: rocksample_15_15
factory:
  _target_: hybridsa.domains.rocksample.make_rocksample_problem
  n: 15
  k: 15
  half_efficiency: 20.0
  discount: 0.95
  max_steps: 100
