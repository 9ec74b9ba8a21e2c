# Evaluation runs: python eval/evaluate.py [experiment=NAME] [eval.episodes=N] [planner.budget=...]
defaults:
  - eval_schema
  - domain: tiger
  - planner: pomcp
  - _self_
  - experiment: tiger   # after _self_, so an experiment may set its own eval.episodes (quick protocol)
  - belief: null        # belief=particles: the main planner's belief (conf/belief/; null: as the planner says)

# The trained network of every planner that uses one (pomcp_guided, net_greedy): one override,
# checkpoint=PATH, sets it for all of them.
checkpoint: outputs/train/${domain.name}/checkpoint.pt

# The search back end of every engine planner (one override): auto = the compiled kernel where the
# model, leaf evaluator and prior lower, else the Python engine; python; compiled (refuses what
# does not lower). episodes.csv's `engine` column says which ran.
backend: auto

eval:
  episodes: 50
  seed: 0
  progress: true

hydra:
  callbacks:
    # refuse an unwritable or busy output directory in one line, before Hydra writes its log there
    run_dir_check:
      _target_: hybridsa.experiments.cli.RunDirCheck
  run:
    dir: outputs/eval/${experiment.name}/${now:%Y-%m-%d_%H-%M-%S}
  sweep:
    dir: multirun/eval/${experiment.name}/${now:%Y-%m-%d_%H-%M-%S}
    subdir: ${hydra.job.num}
