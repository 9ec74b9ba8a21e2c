# The seed-like SeaGrid: every current's push probability is a Chebyshev polynomial of θ of degree <= 12
# (the seed's degree cap), rho(θ) = A (δ + (1 - 2δ)(1 ± T_k(2θ - 1))/2), so an error of 1/(2k) in θ takes it
# from its floor to its peak: the seed's "a slight deviation from the true parameter values would result in
# significantly different transition probabilities". A reef with three one-cell channels: the centre and
# west ones carry southward jets of twice the glider's speed (closed where rho > 1/2, in other θ_v bands for
# each), the east one an eastward jet against its wall (slow for some θ_h, never closed); probe currents on
# the way north from the start show the channels' responses. No shoals: a run that hits the 75-step limit is
# the failure. Formulas: hybridsa/domains/seagrid_fields.py (ripple); measurements: docs/ch5.md,
# "How peaked the likelihood is".
defaults:
  - domain_schema
  - _self_

name: seagrid_ripple
factory:
  _target_: hybridsa.domains.seagrid.make_seagrid_field_problem
  field: ripple
  max_steps: 75
  degree_cap: 12
  reduce_method: positive
  failure_cost: 75.0
  lanes_x: [2, 8, 14]   # west, centre, east channel columns
  reef_rows: [5, 7]     # the reef's first and last rows
  k_centre: 12          # degree in θ_v of the centre channel's (and the (8, 2) probe's) response
  k_west: 9             # degree in θ_v of the west channel's (and the (8, 4) probe's) response, sign -1
  k_east: 11            # degree in θ_h of the east channel's response
  k_probe_h: [7, 10]    # degrees in θ_h of the probes at (8, 1) and (8, 3)
  amplitude: 0.9        # channel push probabilities lie in [A δ, A (1 - δ)]
  probe_amplitude: 0.6
  background: 0.8      # every other sea cell: a 1-speed current, degree 5..12 (see the generator)
  floor: 0.02           # δ: no probability below A δ (keeps the monomial form >= 0 under round-off)
