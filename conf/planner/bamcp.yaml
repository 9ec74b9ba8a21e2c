# Renamed: planner=bamcp is now planner=hp2. A planner config's file name is its results label, and
# "thesis" (not "seed") names the reproduced work. The old name works, with a warning, until the next release.
defaults:
  - hp2
  - _self_

renamed_from: bamcp
