# Renamed: planner=whittle is now planner=dahiya_whittle. A planner config's file name is its results label, and
# "thesis" (not "seed") names the reproduced work. The old name works, with a warning, until the next release.
defaults:
  - dahiya_whittle
  - _self_

renamed_from: whittle
