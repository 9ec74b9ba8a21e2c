# POMCP on the skill-game SO-SAS: returns 0 .. 16 (pigs + bonus), five shots per game.
defaults:
  - pomcp
  - _self_

name: pomcp_skill
settings:
  max_depth: 5
  exploration: 8.0
