# Renamed: planner=sosas_lincomb is now planner=sosas. A planner config's file name is its results label, and
# "thesis" (not "seed") names the reproduced work. The old name works, with a warning, until the next release.
defaults:
  - sosas
  - _self_

renamed_from: sosas_lincomb
