# @package _global_
# The 1/100 comparison, seq_3x10: choosing guided search's settings at 100 simulations on seeds of their own (eval.seed=1),
# apart from the seeds (eval.seed=0) of the comparison with pure search in hundredth_seq_3x10.yaml, so that the
# choice does not fit the noise of the test it is used in. Rows: the setting of hundredth_seq_3x10 and one change each.
# (The later confirmations on 2000 seeds with eval.seed=1 include these 500; the check kept the setting in use.)
#   python eval/evaluate.py experiment=hundredth_seq_3x10_tune checkpoint=results/learned/hundredth/seq_3x10_net.pt hydra.run.dir=RUN
defaults:
  - /planner@baselines.c05: pomcp_guided
  - /planner@baselines.c2: pomcp_guided
  - /planner@baselines.c4: pomcp_guided
  - /planner@baselines.mix0: pomcp_guided
  - /planner@baselines.mix03: pomcp_guided
  - /planner@baselines.final_q: pomcp_guided
  - override /domain: seq_3x10
  - override /planner: pomcp_guided

experiment:
  name: hundredth_seq_3x10_tune
  reference: null

eval:
  episodes: 500
  seed: 1
  interleave: true

planner:
  name: guided_base
  budget: 100
  settings: {max_depth: 10, exploration: 1.0, selection: puct, final: visits}
  factory: {belief_at: root}

baselines:
  c05:
    name: guided_c0.5
    budget: 100
    settings: {max_depth: 10, exploration: 0.5, selection: puct, final: visits}
    factory: {belief_at: root}
  c2:
    name: guided_c2
    budget: 100
    settings: {max_depth: 10, exploration: 2.0, selection: puct, final: visits}
    factory: {belief_at: root}
  c4:
    name: guided_c4
    budget: 100
    settings: {max_depth: 10, exploration: 4.0, selection: puct, final: visits}
    factory: {belief_at: root}
  mix0:
    name: guided_mix0
    budget: 100
    settings: {max_depth: 10, exploration: 1.0, selection: puct, final: visits}
    factory: {belief_at: root, prior_mix: 0.0}
  mix03:
    name: guided_mix0.3
    budget: 100
    settings: {max_depth: 10, exploration: 1.0, selection: puct, final: visits}
    factory: {belief_at: root, prior_mix: 0.3}
  final_q:
    name: guided_final_q
    budget: 100
    settings: {max_depth: 10, exploration: 1.0, selection: puct, final: q}
    factory: {belief_at: root}

# the committed net of this experiment (docs/learned/hundredth_beliefs.md); checkpoint=PATH replaces it
checkpoint: ${repo:results/learned/hundredth/seq_3x10_net.pt}
