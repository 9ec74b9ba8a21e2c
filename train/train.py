"""Train value/policy networks over beliefs: ``python train/train.py [domain=...] [trainer.iterations=N]``.

Writes TensorBoard logs and checkpoints into the Hydra run directory (default
``outputs/train/<domain>``, fixed so that ``trainer.resume=true`` finds the run again) and prints
how to look at them and how to evaluate the checkpoint against the pure planner.
``trainer.resume=true`` continues the latest run there (``force``: with changed hyperparameters); a
fresh run moves an older one to ``archive/<run id>/`` (see hybridsa/learn/train_dir.py).
Same function as the ``hybridsa-train`` console script.
"""

from hybridsa.learn.cli import train_main

if __name__ == "__main__":
    train_main()
