# BAMCP-PF as in the thesis (Ch.5): low-variance (systematic) resampling after every update and
# jitter "N(0, 0.01)". The thesis does not say whether 0.01 is a variance or a deviation: run both,
# jitter_scale: var (σ = 0.1, as bamcp_pf) and jitter_scale: std (σ = 0.01), e.g. as a sweep
# 'experiment.sweep={baselines.bamcp_pf.belief.jitter_scale:[var,std]}'. No reinvigoration.
defaults:
  - hp2
  - _self_

name: bamcp_pf_thesis
budget: null
belief:
  _target_: hybridsa.models.hppmdp.particle_belief
  kind: filter
  num_particles: 100
  jitter: 0.01
  jitter_scale: var       # var | std
  on_deprivation: keep    # counted in episodes.csv `deprivations`
