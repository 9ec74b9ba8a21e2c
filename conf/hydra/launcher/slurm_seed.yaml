# @package hydra.launcher
# Renamed: hydra/launcher=slurm_seed is now hydra/launcher=slurm_thesis ("thesis", not "seed", names the
# reproduced work). The old name works, with a warning, until the next release.
defaults:
  - slurm_thesis
