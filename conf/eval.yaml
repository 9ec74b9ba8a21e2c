# Evaluation runs: python eval/evaluate.py [experiment=NAME] [eval.episodes=N] [planner.budget=...]
defaults:
  - eval_schema
  - domain: tiger
  - planner: pomcp
  - _self_
  - experiment: tiger   # after _self_, so an experiment may set its own eval.episodes (quick protocol)

eval:
  episodes: 50
  seed: 0
  progress: true

hydra:
  run:
    dir: outputs/eval/${experiment.name}/${now:%Y-%m-%d_%H-%M-%S}
  sweep:
    dir: multirun/eval/${experiment.name}/${now:%Y-%m-%d_%H-%M-%S}
    subdir: ${hydra.job.num}
