# The UAV SO-SAS (Ch.4) truncated to 12 decisions: small enough for the exact solver
# (about 7,900 belief-tree entries), used by the regret study.
defaults:
  - domain_schema
  - _self_

name: uav_h12
factory:
  _target_: hybridsa.types.truncate_problem
  horizon: 12
  problem:
    _target_: hybridsa.domains.uav.make_uav_problem
    n_f_d: 3.0
