# Renamed: planner=bamcp_theta_leaf is now planner=hp2_theta_leaf. A planner config's file name is its results label, and
# "thesis" (not "seed") names the reproduced work. The old name works, with a warning, until the next release.
defaults:
  - hp2_theta_leaf
  - _self_

renamed_from: bamcp_theta_leaf
