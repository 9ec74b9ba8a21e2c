# Tiger with an 8-decision horizon: small enough for the exact solver.
defaults:
  - domain_schema
  - _self_

name: tiger_h8
factory:
  _target_: hybridsa.domains.tiger.make_tiger_problem
  variant: reset
  accuracy: 0.85
  discount: 0.95
  max_steps: 8
