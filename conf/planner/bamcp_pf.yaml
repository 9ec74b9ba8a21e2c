# BAMCP-PF (thesis Ch.5): M particles, reweighted, low-variance (systematic) resampling after
# every update and N(0, 0.01) jitter, clipped to the box. hp2.yaml with another `name` and
# `belief`; on_deprivation: reinvigorate (see bamcp_g.yaml).
defaults:
  - hp2
  - _self_

name: bamcp_pf
budget: null
belief:
  _target_: hybridsa.models.hppmdp.particle_belief
  kind: filter
  num_particles: 100
  jitter_var: 0.01
  on_deprivation: reinvigorate
