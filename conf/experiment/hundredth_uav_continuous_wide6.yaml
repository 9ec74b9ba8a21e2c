# @package _global_
# The 1/100 comparison, Ch.6 at equal wall time on a domain that leaves room for search effort: uav_continuous_wide6 (the
# wide-drift UAV on 6 waypoints).  Guided search (frozen-belief net leaf; the net reads the particle moments,
# features.quantiles=[], 32 hidden units) against pure search, the rows of hundredth_uav_continuous_wide.
#   python train/train.py domain=uav_continuous_wide6 trainer.iterations=30 trainer.targets=selfplay \
#     trainer.belief_at=root trainer.value_target=return trainer.selfplay_episodes=8 trainer.selfplay_budget=3000 \
#     trainer.eval_episodes=20 trainer.eval_budget=100 trainer.updates_per_iteration=200 trainer.search.max_depth=40 \
#     trainer.search.exploration=300.0 'features.quantiles=[]' net.hidden=32 hydra.run.dir=TRAIN
#   python eval/evaluate.py experiment=hundredth_uav_continuous_wide6 checkpoint=results/learned/hundredth/uav_continuous_wide6_net.pt \
#     '~baselines.pure' '~baselines.pure_time' '~baselines.guided_time' 'planner.budget=[3]' \
#     'baselines.pure_same.budget=[25,40,50,75,100]' eval.seed=17 eval.episodes=6000 hydra.run.dir=RUN
# hundredth_uav_continuous_wide6_references.yaml has the 1/100 rows and the clairvoyant / θ-blind references.
defaults:
  - hundredth_uav_continuous_wide
  - override /domain: uav_continuous_wide6

experiment:
  name: hundredth_uav_continuous_wide6

# the committed net of this experiment (docs/learned/hundredth_beliefs.md); checkpoint=PATH replaces it
checkpoint: ${repo:results/learned/hundredth/uav_continuous_wide6_net.pt}
