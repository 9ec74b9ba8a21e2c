# @package _global_
# Seed §4.1: the true human is 0.625·MC_1 + 0.375·MC_2. The same BAMCP solves it as the SO-SAS
# (belief over {MC_1, MC_2}: it collapses onto one MC) and as the simplex HP²-MDP (exact Bernstein posterior
# on the 1-simplex), beside the θ-blind (prior mean θ = (0.5, 0.5)) and clairvoyant (θ = (0.625, 0.375))
# rows. Random rollouts for both (the chain is short); equal total time.
# Exact Bayes-optimal costs of both models: python benchmarks/chapters/ch5_lincomb_41.py.
#   python eval/evaluate.py experiment=ch5_lincomb_41 hydra.run.dir=RUN && python eval/ch5_report.py field RUN
defaults:
  - /planner@baselines.theta_blind: theta_blind
  - /planner@baselines.clairvoyant: clairvoyant
  - /planner@baselines.sosas: sosas
  - override /domain: lincomb_41
  - override /planner: hp2

experiment:
  name: ch5_lincomb_41
  sweep:
    domain.factory.robot_cost: [2.0, 3.2]   # 2: the θ-blind policy is optimal; 3.2: learning θ pays (exact costs: ch5_lincomb_41.json)

eval:
  episodes: 200
  equal_total_time: true
  interleave: true

planner:
  budget: 0.02
  factory:
    evaluator:
      _target_: hybridsa.planners.search.evaluators.RandomRollout

baselines:
  sosas:
    factory:
      evaluator:
        _target_: hybridsa.planners.search.evaluators.RandomRollout
