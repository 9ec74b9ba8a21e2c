"""Run an experiment: ``python eval/evaluate.py [experiment=NAME] [overrides...]``.

Writes episodes.csv, summary.json and the figure into the Hydra run directory and prints it.
"""

from __future__ import annotations

import hydra
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig

from hybridsa.experiments.config import register_configs
from hybridsa.experiments.run import run, smallest_zero_regret_budget

register_configs()


@hydra.main(version_base="1.3", config_path="../conf", config_name="eval")
def main(cfg: DictConfig) -> None:
    out = HydraConfig.get().runtime.output_dir
    summary = run(cfg, out)
    for row in summary["rows"]:
        print(f"  {row['planner']:>14s} {row['setting']}  mean={row['mean']:9.3f}  "
              f"95% CI [{row['ci95_low']:.3f}, {row['ci95_high']:.3f}]  n={row['n']}")
    print(f"results written to {out} (episodes.csv, summary.json, {summary['experiment']}.png)")
    for ref in summary.get("reference", []):
        print(f"exact optimum V* = {ref['value']:.4f} at {ref['setting'] or 'the default setting'} "
              f"({ref['entries']} belief-tree entries)")
    if summary.get("reference"):
        b = smallest_zero_regret_budget(summary, cfg.planner.name)
        print(f"smallest_zero_regret_budget[{cfg.domain.name}]={b}")


if __name__ == "__main__":
    main()
