"""Hydra entry points shared by ``eval/evaluate.py`` and the ``hybridsa-eval`` console script.

The configs live in the repository's ``conf/`` (an editable install, as the README does, keeps
them beside the package).
"""

from __future__ import annotations

import sys
import warnings
from pathlib import Path

import hydra
from hydra.core.hydra_config import HydraConfig
from hydra.experimental.callback import Callback
from omegaconf import DictConfig

from hybridsa.experiments.config import register_configs
from hybridsa.experiments.run import run, smallest_zero_regret_budget, zero_regret_margin
from hybridsa.experiments.run_lock import RunDirInUse, check_not_locked, unwritable_reason
from hybridsa.runs.validate import ConfigError, check_budgets, check_domain, check_planners, validate_config

CONF_DIR = str(Path(__file__).resolve().parents[2] / "conf")
register_configs()


def report(cfg: DictConfig, summary: dict, out: str) -> None:
    """Print the summary rows, where the files went, and the exact optimum / regret line."""
    for row in summary["rows"]:
        print(
            f"  {row['planner']:>14s} {row['setting']}  mean={row['mean']:9.3f}  "
            f"95% CI [{row['ci95_low']:.3f}, {row['ci95_high']:.3f}]  n={row['n']}"
        )
    for skip in summary.get("skipped", []):
        print(f"  {skip['planner']:>14s} skipped: {skip['reason']}")
    print(f"results written to {out} (episodes.csv, summary.json, {summary['experiment']}.png)")
    for ref in summary.get("reference", []):
        print(
            f"exact optimum V* = {ref['value']:.4f} at {ref['setting'] or 'the default setting'} "
            f"({ref['entries']} belief-tree entries)"
        )
    if summary.get("reference"):
        b = smallest_zero_regret_budget(summary, cfg.planner.name, cfg.domain.name)
        print(f"smallest_zero_regret_budget[{cfg.domain.name}]={b}  ({zero_regret_margin(summary, cfg.domain.name)})")


class RunDirCheck(Callback):
    """Refuse an output directory that cannot be written, or that another eval run holds, in one line.

    Runs at Hydra's ``on_run_start`` / ``on_multirun_start`` (conf/eval.yaml ``hydra.callbacks``): before
    Hydra creates the directory, opens its job log there and writes ``.hydra/``.  A single run also checks the
    domain's inputs there (:func:`hybridsa.runs.validate.check_domain`: a missing or malformed ``.pomdp`` file); a
    sweep's jobs check theirs in :func:`hybridsa.experiments.run.run`, since a sweep may set the file per job. Without it a read-only
    directory ends in Hydra's "Unable to configure handler 'file'" with the cause buried, and a second
    run into a busy directory would overwrite the first one's ``.hydra/`` files before :func:`run` refuses it.
    """

    def on_run_start(self, config: DictConfig, **kwargs) -> None:
        _refuse_output_dir("hydra.run.dir", config.hydra.run.dir, locked_too=True)
        check_budgets(config)  # warns before Hydra prints anything else
        try:  # a missing or malformed domain input (a .pomdp file), or a factory key no factory takes, is refused
            check_domain(config)  # before the directory exists too
            check_planners(config)
        except ConfigError as err:
            sys.exit(f"config error: {err}")

    def on_multirun_start(self, config: DictConfig, **kwargs) -> None:
        _refuse_output_dir("hydra.sweep.dir", config.hydra.sweep.dir, locked_too=False)
        _warn_renamed_launcher(config)


#: hydra/launcher configs chosen by an old name -> the new one (the old file is a shim for one release)
RENAMED_LAUNCHERS = {"slurm_seed": "slurm_thesis"}


def _warn_renamed_launcher(config: DictConfig) -> None:
    old = config.hydra.runtime.choices.get("hydra/launcher")
    if old in RENAMED_LAUNCHERS:
        warnings.warn(
            f"hydra/launcher={old} is renamed hydra/launcher={RENAMED_LAUNCHERS[old]}; use the new name: the old "
            "one goes in the next release.",
            FutureWarning,
            stacklevel=2,
        )


def _refuse_output_dir(key: str, path: str, locked_too: bool) -> None:
    """Exit with one line when ``path`` cannot be written (or, with ``locked_too``, another run holds it)."""
    reason = unwritable_reason(path)
    if reason is not None:
        sys.exit(f"config error: {key}: cannot write results into {path}: {reason}")
    if locked_too:
        try:
            check_not_locked(path)
        except RunDirInUse as err:
            sys.exit(f"error: {key}: {err}")


@hydra.main(version_base="1.3", config_path=CONF_DIR, config_name="eval")
def eval_main(cfg: DictConfig) -> None:
    """Run an experiment into the Hydra run directory and report it."""
    try:
        validate_config(cfg)
    except ConfigError as err:
        sys.exit(f"config error: {err}")
    out = HydraConfig.get().runtime.output_dir
    try:
        summary = run(cfg, out)
    except ConfigError as err:  # found while preparing the run (a missing checkpoint): nothing written
        sys.exit(f"config error: {err}")
    except RunDirInUse as err:
        sys.exit(f"error: {err}")
    report(cfg, summary, out)
