# §4.1's SO-SAS: BAMCP on the SO-SAS of a lincomb_41 problem (the human is MC_1 *or* MC_2,
# uniform prior; hybridsa.domains.sa_mixture.lincomb_sosas_model), its categorical belief updated on the
# real (mixture) human. hp2.yaml with another model and belief.
defaults:
  - hp2
  - _self_

name: sosas
budget: null
factory:
  model:
    _target_: hybridsa.domains.sa_mixture.lincomb_sosas_model
    _partial_: true
belief:
  _target_: hybridsa.domains.sa_mixture.lincomb_sosas_belief
