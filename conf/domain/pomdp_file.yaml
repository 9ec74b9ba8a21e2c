defaults:
  - domain_schema
  - _self_

# Your own Cassandra .pomdp file: python eval/evaluate.py experiment=pomdp_file domain.factory.path=FILE
# (hybridsa.io.make_file_problem; "bundled:NAME" names a file of hybridsa/domains/data). The path is required:
# a missing, unreadable or malformed file is refused, naming the path (and the line), before a run directory is
# written. The file's start distribution is the prior and draws the true hidden state; its discount is the
# planners'. Episodes are continuing, cut off after max_steps decisions (no failure).
name: pomdp_file
factory:
  _target_: hybridsa.io.make_file_problem
  path: ???
  max_steps: 20
