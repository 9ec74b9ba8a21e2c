# Training runs: python train/train.py [domain=NAME] [trainer.iterations=N] [trainer.resume=true]
# The run directory is fixed per domain so that trainer.resume=true finds it again; a fresh run into it
# moves the run there to archive/<run id>/ first (hybridsa/learn/train_dir.py).
defaults:
  - train_schema
  - domain: tiger
  - net: mlp
  - trainer: default
  - _self_

features:
  max_togo: null      # steps-to-go one-hot cap; null: the problem's horizon (search depth if continuing)
  poly_degree: null   # Bernstein degree of polynomial-belief features (null: the belief's default)
  quantiles: [0.1, 0.5, 0.9]
  categorical: probs  # a categorical belief: probs (X numbers) | summary (the model's hidden_summary(): RockSample's rock marginals)

hydra:
  run:
    dir: outputs/train/${domain.name}
  sweep:
    dir: multirun/train/${now:%Y-%m-%d_%H-%M-%S}
    subdir: ${hydra.job.num}
