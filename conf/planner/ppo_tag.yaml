# The PPO baseline (hybridsa/envs/ppo.py): torchrl's ClipPPOLoss + GAE on the belief features,
# played as a fixed policy (most probable legal action). Trained by
#   PYTHONPATH=. nice -n 10 python benchmarks/peers/train_ppo.py --domain tag
# (results/standard_problems/ppo_tag_train.json records frames and training time).
defaults:
  - planner_schema
  - _self_

name: ppo_tag
factory:
  _target_: hybridsa.envs.ppo.ppo_policy   # budgetless
  checkpoint: results/standard_problems/ppo_tag.pt
