# @package _global_
# The 1/100 comparison on grid5: guided search (the frozen-belief net leaf, belief_at=root, compiled) at 100 simulations per
# decision against pure search at 100x that (10^4), and both at equal wall time (0.01 s per decision).
#   python train/train.py domain=grid5 trainer.iterations=30 trainer.targets=selfplay trainer.belief_at=root \
#     trainer.search.max_depth=40 trainer.search.exploration=5.0 hydra.run.dir=TRAIN   (docs/learned/hundredth.md has the full command)
#   python eval/evaluate.py experiment=hundredth_grid5 checkpoint=TRAIN/checkpoint.pt hydra.run.dir=RUN
#   python -m hybridsa.experiments.hundredth --domain grid5 --out results/learned/hundredth --arm guided=RUN:pomcp_guided \
#     --arm pure_100x=RUN:pomcp_100x --arm guided_time=RUN:pomcp_guided_time --arm pure_time=RUN:pomcp_time \
#     --compare guided pure_100x 100x --compare guided_time pure_time equal_time
defaults:
  - /planner@baselines.pure: pomcp
  - /planner@baselines.pure_same: pomcp
  - /planner@baselines.pure_time: pomcp
  - /planner@baselines.guided_time: pomcp_guided
  - override /domain: grid5
  - override /planner: pomcp_guided

experiment:
  name: hundredth_grid5
  reference: null

eval:
  episodes: 500
  interleave: true

planner:
  budget: 100
  settings: {max_depth: 40, exploration: 5.0, selection: puct, final: visits}
  factory: {belief_at: root}

baselines:
  pure:
    name: pomcp_100x
    budget: 10000
    settings: {max_depth: 40, exploration: 5.0, selection: ucb1, final: q}
  pure_same:   # pure search at the guided budget: how much headroom the domain leaves
    name: pomcp_same
    budget: 100
    settings: {max_depth: 40, exploration: 5.0, selection: ucb1, final: q}
  pure_time:
    name: pomcp_time
    budget: 0.01
    settings: {max_depth: 40, exploration: 5.0, selection: ucb1, final: q}
  guided_time:
    name: pomcp_guided_time
    budget: 0.01
    settings: {max_depth: 40, exploration: 5.0, selection: puct, final: visits}
    factory: {belief_at: root}
