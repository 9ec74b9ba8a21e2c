# QMDP (planners/qmdp.py): value iteration on the fully observable MDP over (s, x), then the action that maximises
# the belief-weighted Q. Budgetless. Finite horizon (the problem's max_steps) when the problem has one or no
# discount, else the discounted infinite-horizon MDP. Tabular POMDPs only (TabularPOMDP, SparsePOMDP).
defaults:
  - planner_schema
  - _self_

name: qmdp
factory:
  _target_: hybridsa.planners.make.qmdp   # budgetless
  max_bytes: 1073741824    # size guard: the Q tables (8 x horizon x states x actions bytes) must fit in 1 GiB
  epsilon: 1.0e-9
