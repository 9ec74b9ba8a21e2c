# BAMCP-G (Guez et al. 2014; thesis Ch.5): M particles drawn once from the prior, Bayes-reweighted
# (thesis eq. 2). hp2.yaml with another `name` and `belief`.
# on_deprivation: reinvigorate -- if every particle has zero likelihood the belief redraws M
# particles from the prior (counted in `reinvigorations`) instead of aborting the run.
defaults:
  - hp2
  - _self_

name: bamcp_g
budget: null            # follow the main planner's budgets (equal wall time)
belief:
  _target_: hybridsa.models.hppmdp.particle_belief
  kind: weighted
  num_particles: 100
  on_deprivation: reinvigorate
