# SIMULATED stand-in for the seed's Angry Birds study (Ch.4 section 5.2): 5 birds, 6 pigs, toy hit
# models (hybridsa/domains/skill_game.py). p_d: % of games with the skilled human; p_m: the model's
# % ("same" = p_d). world: "simulator" (shot-level game) or "model" (the estimated SO-SAS itself).
defaults:
  - domain_schema
  - _self_

name: skill_game
factory:
  _target_: hybridsa.domains.skill_game.make_skill_game_problem
  p_d: 50
  p_m: same
  games: 150
  seed: 0
  world: simulator
