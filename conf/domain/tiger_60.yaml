# Continuing Tiger with 60 decisions: the scoreboard's Tiger (hybridsa/experiments/scoreboard.py, tiger60).
defaults:
  - domain_schema
  - _self_

name: tiger_60
factory:
  _target_: hybridsa.domains.tiger.make_tiger_problem
  variant: reset
  accuracy: 0.85
  discount: 0.95
  max_steps: 60
