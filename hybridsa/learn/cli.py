"""Hydra entry point shared by ``train/train.py`` and the ``hybridsa-train`` console script."""

from __future__ import annotations

import sys
from pathlib import Path

import hydra
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig

from hybridsa.learn.config import register_train_configs, validate_train_config
from hybridsa.learn.trainer import train
from hybridsa.runs.validate import ConfigError

CONF_DIR = str(Path(__file__).resolve().parents[2] / "conf")
register_train_configs()


@hydra.main(version_base="1.3", config_path=CONF_DIR, config_name="train")
def train_main(cfg: DictConfig) -> None:
    """Train into the Hydra run directory, then print where to look and how to evaluate.

    A bad config, or a resume refused for another config, exits with one ``config error: ...`` line
    (as eval does) before the run writes anything (Hydra's own ``.hydra/`` and log are written earlier).
    """
    out = HydraConfig.get().runtime.output_dir
    try:
        validate_train_config(cfg)
        m = train(cfg, out)
    except ConfigError as err:
        sys.exit(f"config error: {err}")
    if m["already_done"]:
        print(
            f"nothing to do: run {m['run_id']} in {out} already has {m['iteration']} iterations "
            f"(trainer.iterations={cfg.trainer.iterations}); raise trainer.iterations to continue it"
        )
        print(f"checkpoint: {out}/checkpoint.pt")
        return
    shown = {k: round(v, 4) for k, v in m.items() if isinstance(v, float)}
    print(f"finished iteration {m['iteration']} of run {m['run_id']}: {shown}")
    print(f"checkpoint: {out}/checkpoint.pt")
    print(f"TensorBoard: tensorboard --logdir {out}/tb")
    print(
        f"evaluate against the pure planner: python eval/evaluate.py experiment=guided_vs_pure "
        f"domain={cfg.domain.name} checkpoint={out}/checkpoint.pt"
    )
