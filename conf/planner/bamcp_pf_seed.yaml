# Renamed: planner=bamcp_pf_seed is now planner=bamcp_pf_thesis. A planner config's file name is its results label, and
# "thesis" (not "seed") names the reproduced work. The old name works, with a warning, until the next release.
defaults:
  - bamcp_pf_thesis
  - _self_

renamed_from: bamcp_pf_seed
