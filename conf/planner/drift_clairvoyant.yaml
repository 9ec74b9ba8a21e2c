# Ch.6 references for a drifting θ (hybridsa/planners/baselines/drift_references.py): pure search from the clairvoyant root
# belief (a point at the world's current true θ) or the θ-blind one (the prior pushed through the drift of the
# actions taken, never weighted by outcomes). clairvoyant − θ-blind bounds what inferring θ can add.
defaults:
  - planner_schema
  - _self_

name: drift_clairvoyant
budget: 10000
settings:
  max_depth: 40
  exploration: 300.0
  selection: ucb1
  reuse_tree: true        # as the pure search it is compared with (hundredth_uav_continuous.yaml)
  final: q
factory:
  _target_: hybridsa.planners.baselines.drift_references.drift_reference
  mode: clairvoyant       # clairvoyant | blind
  num_particles: 200
  backend: ${backend}
  evaluator:
    _target_: hybridsa.planners.search.evaluators.RandomRollout
