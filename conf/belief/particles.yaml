# @package planner.belief
# The main planner's belief as n unweighted particles over the hidden index, with POMCP's reinvigoration
# (hybridsa/beliefs/state_particles.py), instead of the problem's exact prior:
#   python eval/evaluate.py experiment=standard domain=rocksample_11_11 belief=particles
#   python eval/evaluate.py experiment=standard domain=tag belief=particles planner.belief.num_particles=1000
# POMCP's particle count equals its simulation count: set num_particles to the budget when comparing with it.
# Deprivations (every particle ruled out) and reinvigorated particles are counted in episodes.csv.
_target_: hybridsa.beliefs.state_particles.state_particle_belief
num_particles: 4096           # n
reinvigorate_fraction: 0.0625 # n/16 particles replaced from the domain's proposal each real step (POMCP)
max_tries: 16                 # at most max_tries x (particles wanted) proposal candidates per update
move: true                    # the model's move_hidden after each update, where it has one (RockSample)
proposal: auto                # auto: the model's propose_hidden (RockSample's rock flip), else current particles
                              # (the prior on a deprivation); prior: prior draws for every reinvigorated particle
