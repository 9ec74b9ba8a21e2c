# POMCP on the UAV SO-SAS (thesis Ch.4): returns -200 .. -400 petrol, so c is of their spread.
defaults:
  - pomcp
  - _self_

name: pomcp_uav
settings:
  max_depth: 40
  exploration: 60.0
