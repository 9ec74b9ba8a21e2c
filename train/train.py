"""Train value/policy networks over beliefs: ``python train/train.py [domain=...] [trainer.iterations=N]``.

Writes TensorBoard logs and checkpoints into the Hydra run directory (default
``outputs/train/<domain>``, fixed so that ``trainer.resume=true`` finds the run again) and prints
how to look at them and how to evaluate the checkpoint against the pure planner.
"""

from __future__ import annotations

import hydra
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig

from hybridsa.learn.config import register_train_configs
from hybridsa.learn.trainer import train

register_train_configs()


@hydra.main(version_base="1.3", config_path="../conf", config_name="train")
def main(cfg: DictConfig) -> None:
    out = HydraConfig.get().runtime.output_dir
    m = train(cfg, out)
    shown = {k: round(v, 4) for k, v in m.items() if isinstance(v, float)}
    print(f"finished iteration {m['iteration']}: {shown}")
    print(f"checkpoint: {out}/checkpoint.pt")
    print(f"TensorBoard: tensorboard --logdir {out}/tb")
    print(f"evaluate against the pure planner: python eval/evaluate.py experiment=guided_vs_pure "
          f"domain={cfg.domain.name} planner.factory.checkpoint={out}/checkpoint.pt")


if __name__ == "__main__":
    main()
