# Seed Ch.7 §6.1 sequential tasks: 2 robot(s) x 10 tasks, one human with θ ~ U[0, 1] hidden
# (hybridsa/domains/sequential_tasks.py has the task table).
defaults:
  - domain_schema
  - _self_

name: seq_2x10
factory:
  _target_: hybridsa.domains.sequential_tasks.make_sequential_problem
  num_robots: 2
  num_tasks: 10
