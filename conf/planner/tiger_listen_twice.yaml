# Renamed: planner=tiger_listen_twice is now planner=listen_twice. A planner config's file name is its results label, and
# "thesis" (not "seed") names the reproduced work. The old name works, with a warning, until the next release.
defaults:
  - listen_twice
  - _self_

renamed_from: tiger_listen_twice
