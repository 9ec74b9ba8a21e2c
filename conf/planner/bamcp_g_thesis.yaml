# BAMCP-G as the thesis ran it: M prior draws fixed for the whole run, Bayes-reweighted,
# NO reinvigoration. If every particle is ruled out the observation is skipped (weights kept) and
# counted (episodes.csv `deprivations`); bamcp_g.yaml keeps the reinvigorating variant as an option.
defaults:
  - bamcp_g
  - _self_

name: bamcp_g_thesis
belief:
  on_deprivation: keep
