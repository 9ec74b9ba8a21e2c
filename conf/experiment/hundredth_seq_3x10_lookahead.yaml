# @package _global_
# The 1/100 comparison on seq_3x10 (Ch.7): the net's exact one-step lookahead (hybridsa/learn/lookahead.py: the outcome
# expectation and each outcome's posterior exact, the net's value below; at most 64 net evaluations per decision)
# against pure search at 10^4 simulations, and against pure search given at least the lookahead's wall time.
#   python eval/evaluate.py experiment=hundredth_seq_3x10_lookahead checkpoint=results/learned/hundredth/seq_3x10_vroot_net.pt \
#     hydra.run.dir=RUN
defaults:
  - /planner@baselines.pure: pomcp
  - /planner@baselines.pure_time: pomcp
  - override /domain: seq_3x10
  - override /planner: net_lookahead

experiment:
  name: hundredth_seq_3x10_lookahead
  reference: null

eval:
  episodes: 500
  interleave: true

baselines:
  pure:
    name: pomcp_100x
    budget: 10000
    settings: {max_depth: 10, exploration: 1.0, selection: ucb1, final: q}
  pure_time:   # seconds per decision, for the curve; the equal-time row is whichever took at least the lookahead's
               # measured time (in the 2000-seed confirmation: pure at 10^4, 29.3 against 28.8 ms)
    name: pomcp_time
    budget: [0.01, 0.02]
    settings: {max_depth: 10, exploration: 1.0, selection: ucb1, final: q}

# the committed net of this experiment (docs/learned/hundredth_beliefs.md); checkpoint=PATH replaces it
checkpoint: ${repo:results/learned/hundredth/seq_3x10_vroot_net.pt}
