# Renamed: planner=drift_reference is now planner=drift_clairvoyant. A planner config's file name is its results label, and
# "thesis" (not "seed") names the reproduced work. The old name works, with a warning, until the next release.
defaults:
  - drift_clairvoyant
  - _self_

renamed_from: drift_reference
