# Renamed: planner=bamcp_pf_seed_vleaf is now planner=bamcp_pf_thesis_vleaf. A planner config's file name is its results label, and
# "thesis" (not "seed") names the reproduced work. The old name works, with a warning, until the next release.
defaults:
  - bamcp_pf_thesis_vleaf
  - _self_

renamed_from: bamcp_pf_seed_vleaf
