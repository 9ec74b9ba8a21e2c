# Renamed: planner=bamcp_vleaf is now planner=hp2_vleaf. A planner config's file name is its results label, and
# "thesis" (not "seed") names the reproduced work. The old name works, with a warning, until the next release.
defaults:
  - hp2_vleaf
  - _self_

renamed_from: bamcp_vleaf
