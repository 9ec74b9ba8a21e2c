"""Structured config schemas (registered in Hydra's ConfigStore) for eval runs.

Each YAML in conf/ is validated against these dataclasses, so a misspelt key or a wrong type
fails at composition with the key named (e.g. ``planner.settings.max_depth=abc``); ranges and
budgets (``eval.episodes=-1``, ``planner.budget=-5``) fail right after, in
:func:`hybridsa.runs.validate.validate_config`, before anything runs.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from hydra.core.config_store import ConfigStore
from omegaconf import MISSING

from hybridsa.runs.schema import DomainConfig, PlannerConfig, register_run_schemas
from hybridsa.runs.validate import rule


@dataclass
class ExperimentConfig:
    """Attributes:
    name: the experiment's label (results, figure file name).
    sweep: ``{config.path: [values]}`` swept in a grid; the last path component names the
        value in the ``setting`` column.
    plot: figure options (x, y: "return" or "regret", logx, xlabel, ylabel, title).
    reference: "exact" adds the exact Bayes-optimal root value V* of each setting to the
        summary and a regret (V* - mean return, with its 95% interval) to every row.
    """

    name: str = MISSING
    sweep: dict = field(default_factory=dict)
    plot: dict = field(default_factory=dict)
    reference: str | None = None


@dataclass
class EvalSettings:
    """Attributes:
    episodes: episodes per (planner, setting).
    seed: base seed; episode i uses seed ``seed * 1_000_000 + i`` for every planner.
    progress: show a tqdm bar (off when the CI environment variable is set).
    workers: episodes run in this many worker processes (1: in-process); results do not
        depend on it, only the row order of episodes.csv does.
    seed_per_setting: give every swept setting (budgets excluded) its own episode seeds, so a
        sweep over random instances (maps) does not replay the same worlds in each.
    equal_total_time: with seconds budgets, the real belief update is charged to the next
        decision's budget (``run_episode(charge_belief_update=True)``): equal *total* time per
        decision, as the seed compares beliefs; summary.json splits the time either way.
    interleave: run the episodes seed by seed (every planner on seed i before seed i + 1) instead of
        planner by planner, so that with seconds budgets on a shared machine every planner meets the
        same load over the run (paired rows then also run minutes, not hours, apart). Results do not
        depend on it, only the row order of episodes.csv does.
    """

    episodes: int = field(default=20, metadata=rule(ge=1))
    seed: int = field(default=0, metadata=rule(ge=0))
    progress: bool = True
    workers: int = field(default=1, metadata=rule(ge=1))
    seed_per_setting: bool = False
    equal_total_time: bool = False
    interleave: bool = False


@dataclass
class EvalConfig:
    domain: DomainConfig = MISSING
    planner: PlannerConfig = MISSING
    baselines: dict[str, PlannerConfig] = field(default_factory=dict)
    experiment: ExperimentConfig = MISSING
    eval: EvalSettings = field(default_factory=EvalSettings)
    checkpoint: str | None = None  # the network of every planner that uses one (checkpoint=PATH)
    # the search back end of every engine planner: auto (compiled where the configuration lowers), python, compiled
    backend: str = field(default="auto", metadata=rule(choices=("auto", "python", "compiled")))


def register_configs() -> None:
    """Register the schemas; conf/*.yaml name them in their defaults lists."""
    register_run_schemas()
    ConfigStore.instance().store(name="eval_schema", node=EvalConfig)
