# SeaGrid (seed Ch.5 Example 1, Table 1): a glider on a 17x13 grid with land and a double-gyre
# current field (stand-in for Copernicus, see hybridsa/domains/seagrid_currents.py); 5 actions;
# θ = (θh, θv) ~ U[0,1]^2 per run; degree cap 12 (seed); runs halted after 75 steps (failures).
defaults:
  - domain_schema
  - _self_

name: seagrid
factory:
  _target_: hybridsa.domains.seagrid.make_seagrid_problem
  max_steps: 75
  degree_cap: 12
  reduce_method: positive   # the seed's OLS projection is `ols` (signed coefficients -> slower sampling)
