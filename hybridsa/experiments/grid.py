"""An experiment's grid: its swept points and, at each, its rows (the main planner and the baselines) with budgets."""

from __future__ import annotations

import itertools

from omegaconf import DictConfig, OmegaConf

from hybridsa.runs.build_planner import uses_budget
from hybridsa.runs.validate import ConfigError, parse_budget


def _budgets(pcfg: DictConfig, main_budgets: list, key: str) -> list:
    """The budgets a planner runs at: its own, the main planner's (budget None) or [None] (budgetless)."""
    if not uses_budget(pcfg):
        return [None]
    if pcfg.budget is None:
        return main_budgets
    return parse_budget(
        OmegaConf.to_container(pcfg.budget) if OmegaConf.is_list(pcfg.budget) else pcfg.budget, f"{key}.budget"
    )


def grid(cfg: DictConfig) -> list[dict]:
    """The swept settings: a list of ``{config.path: value}`` dicts (one empty dict if no sweep)."""
    sweep = OmegaConf.to_container(cfg.experiment.sweep)
    keys = list(sweep)
    return [dict(zip(keys, vals)) for vals in itertools.product(*(sweep[k] for k in keys))]


def grid_points(cfg: DictConfig):
    """Yield ``(point, config at that point, {short name: value})`` for every swept setting (:func:`grid`)."""
    for point in grid(cfg):
        root = cfg.copy()
        for path, value in point.items():
            OmegaConf.update(root, path, value, merge=False)
        yield point, root, {path.rsplit(".", 1)[-1]: value for path, value in point.items()}


def planner_rows(root: DictConfig) -> list[tuple[str, DictConfig, list]]:
    """The rows of an experiment at one point: ``(config key, planner config, budgets)``, the main planner first.

    Raises:
        ConfigError: the main planner needs a budget and has none, or a budget is not one.
    """
    main_budgets = _budgets(root.planner, [None], "planner")
    if main_budgets == [None] and uses_budget(root.planner):
        raise ConfigError("planner.budget: the main planner needs a budget (planner.budget=...)")
    planners = [("planner", root.planner)] + [(f"baselines.{k}", v) for k, v in root.baselines.items()]
    return [(key, pcfg, _budgets(pcfg, main_budgets, key)) for key, pcfg in planners]
