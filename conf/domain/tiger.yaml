defaults:
  - domain_schema
  - _self_

name: tiger
factory:
  _target_: hybridsa.domains.tiger.make_tiger_problem
  variant: reset        # continuing Tiger (opening resets the tiger), as in pomdp_py
  accuracy: 0.85
  discount: 0.95
  max_steps: 10
