# Seed Ch.7 §6.1 sequential tasks: 1 robot(s) x 6 tasks, one human with θ ~ U[0, 1] hidden
# (hybridsa/domains/sequential_tasks.py has the task table). Small enough for the exact solver.
defaults:
  - domain_schema
  - _self_

name: seq_1x6
factory:
  _target_: hybridsa.domains.sequential_tasks.make_sequential_problem
  num_robots: 1
  num_tasks: 6
