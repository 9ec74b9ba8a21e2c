# Renamed: planner=mixed_human_mdp is now planner=mdp. A planner config's file name is its results label, and
# "thesis" (not "seed") names the reproduced work. The old name works, with a warning, until the next release.
defaults:
  - mdp
  - _self_

renamed_from: mixed_human_mdp
