"""Structured config schemas (registered in Hydra's ConfigStore) for eval runs.

Each YAML in conf/ is validated against these dataclasses, so a misspelt key or a wrong type
fails at composition with the key named (e.g. ``planner.settings.max_depth=abc``).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from hydra.core.config_store import ConfigStore
from omegaconf import MISSING

from hybridsa.planners.mcts import MCTSSettings


@dataclass
class DomainConfig:
    """Attributes:
        name: the domain's label in results files.
        factory: ``{_target_: <callable returning a hybridsa.types.Problem>, **kwargs}``.
    """

    name: str = MISSING
    factory: Any = MISSING


@dataclass
class PlannerConfig:
    """One planner or fixed policy of an experiment.

    Attributes:
        name: label in results files.
        kind: "mcts" (the engine), "policy" (a fixed policy with ``act(s, belief, rng)``) or
            "exact" (the Bayes-optimal finite-horizon policy of planners/exact.py) or "custom"
            (``factory`` builds any Planner: bidding, a guided search loading a checkpoint, ...).
        budget: simulations (int), seconds (float), or a list of them (a sweep); None: follow the
            main planner's budgets (equal-budget comparisons).
        settings: the engine's settings (kind "mcts").
        evaluator: ``{_target_: ...}`` leaf evaluator (default: random rollout).
        prior: ``{_target_: ...}`` PUCT prior (default: uniform when selection is "puct").
        policy: ``{_target_: ...}`` for kind "policy"; built with ``model=<the planning model>``.
        belief: ``{_target_: ...}`` called with ``problem=`` and ``seed=`` to make this planner's belief
            (e.g. particles instead of the exact prior); None: the problem's prior.
        max_entries: kind "exact": refuse past this many belief-tree entries.
        factory: kind "custom": ``{_target_: ...}`` called with ``problem=``, ``seed=`` and
            ``settings=`` (the MCTSSettings above, seeded) that returns a Planner.
    """

    name: str = MISSING
    kind: str = "mcts"
    budget: Any = None
    settings: MCTSSettings = field(default_factory=MCTSSettings)
    evaluator: Any = None
    prior: Any = None
    policy: Any = None
    belief: Any = None
    max_entries: int = 2_000_000
    factory: Any = None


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
    """

    episodes: int = 20
    seed: int = 0
    progress: bool = True
    workers: int = 1
    seed_per_setting: bool = False


@dataclass
class EvalConfig:
    domain: DomainConfig = MISSING
    planner: PlannerConfig = MISSING
    baselines: dict[str, PlannerConfig] = field(default_factory=dict)
    experiment: ExperimentConfig = MISSING
    eval: EvalSettings = field(default_factory=EvalSettings)


def register_configs() -> None:
    """Register the schemas; conf/*.yaml name them in their defaults lists."""
    cs = ConfigStore.instance()
    cs.store(name="eval_schema", node=EvalConfig)
    cs.store(group="planner", name="planner_schema", node=PlannerConfig)
    cs.store(group="domain", name="domain_schema", node=DomainConfig)
