# The PPO baseline (hybridsa/envs/ppo.py): torchrl's ClipPPOLoss + GAE on the belief features,
# played as a fixed policy (most probable legal action). Trained by
#   PYTHONPATH=. nice -n 10 python benchmarks/peers/train_ppo.py --domain tiger60
# (results/standard_problems/ppo_tiger60_train.json records frames and training time).
defaults:
  - planner_schema
  - _self_

name: ppo_tiger60
factory:
  _target_: hybridsa.envs.ppo.ppo_policy   # budgetless
  checkpoint: results/standard_problems/ppo_tiger60.pt
