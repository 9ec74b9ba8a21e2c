# Exact expectimax over the model to `depth` decisions with the trained net's value below
# (hybridsa/learn/lookahead.py): the outcome expectation and each outcome's posterior are exact, so
# the only error left is the net's. Needs an explicit model (predictive, expected_reward); budgetless.
defaults:
  - planner_schema
  - _self_

name: net_lookahead
factory:
  _target_: hybridsa.learn.lookahead.net_lookahead   # budgetless
  checkpoint: ${checkpoint}   # the run's checkpoint (eval.yaml): set it with checkpoint=PATH
  depth: 1
