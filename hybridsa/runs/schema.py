"""Config schemas shared by eval and training: the domain and the planner (Hydra ConfigStore).

A planner config is built by one factory (:func:`hybridsa.runs.build_planner.build_planner`):
``factory._target_`` names a callable ``make(problem, seed, settings, **kwargs)``; its other keys
are the kwargs (nested ``_target_`` entries are instantiated first).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from hydra.core.config_store import ConfigStore
from omegaconf import MISSING, OmegaConf

from hybridsa.planners.search.mcts import MCTSSettings
from hybridsa.runs.validate import rule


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
        budget: simulations (int), seconds (float), or a list of them (a sweep); None: follow the
            main planner's budgets (equal-budget comparisons). Ignored by budgetless factories.
        settings: the engine's settings, handed to the factory (with the planner's seed).
        factory: ``{_target_: make(problem, seed, settings, **kwargs) -> Planner, **kwargs}``; see
            :mod:`hybridsa.planners.make` for the engine, fixed policies and the exact solver.
        belief: ``{_target_: ...}`` called with ``problem=`` and ``seed=`` to make this planner's belief
            (e.g. particles instead of the exact prior); None: the problem's prior.
        renamed_from: the old name a config was chosen by (a shim file kept for one release); validation warns.
    """

    name: str = MISSING
    budget: Any = field(default=None, metadata=rule(budget=True))
    # finite: no inf/nan constant anywhere in them (exploration=inf would run, meaninglessly)
    settings: MCTSSettings = field(default_factory=MCTSSettings, metadata=rule(finite=True))
    factory: Any = field(default=MISSING, metadata=rule(finite=True))
    belief: Any = field(default=None, metadata=rule(finite=True))
    # set only by a shim under a config's old name (conf/planner/bamcp_g_seed.yaml): validation warns
    renamed_from: str | None = field(default=None, metadata=rule(renamed=True))


#: the repository root (an editable install keeps conf/ and docs/ beside the package)
REPO_ROOT = Path(__file__).resolve().parents[2]


def repo_path(relative: str) -> str:
    """The ``${repo:PATH}`` resolver: ``PATH`` under the repository root, as an absolute path.

    Why: a config that names a committed file (an experiment's trained net under docs/learned/) must find
    it from any working directory, and a bare relative path is read against the caller's.
    """
    return str(REPO_ROOT / relative)


def register_run_schemas() -> None:
    """Register ``domain/domain_schema`` and ``planner/planner_schema`` (named by conf/ YAMLs), and the
    ``${repo:PATH}`` resolver (:func:`repo_path`)."""
    if not OmegaConf.has_resolver("repo"):
        OmegaConf.register_new_resolver("repo", repo_path)
    cs = ConfigStore.instance()
    cs.store(group="planner", name="planner_schema", node=PlannerConfig)
    cs.store(group="domain", name="domain_schema", node=DomainConfig)
