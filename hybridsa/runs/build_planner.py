"""The one planner factory: eval, self-play, training and benchmarks build planners here.

A planner config (:class:`hybridsa.runs.schema.PlannerConfig`, or a plain dict of the same
shape) names ``factory._target_``, a callable ``make(problem, seed, settings, **kwargs)``. This
module instantiates the nested ``_target_`` entries of ``factory`` (evaluators, priors, policies,
model builders), then calls the target itself with the problem, the seed and the typed
settings: objects such as the Problem never pass through Hydra (which would turn dataclass
arguments into configs).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import fields, replace
from typing import Any

from hydra.utils import get_method, instantiate
from omegaconf import DictConfig, OmegaConf

from hybridsa.planners.search.mcts import MCTSSettings
from hybridsa.types import Problem

_SETTING_NAMES = {f.name for f in fields(MCTSSettings)}


def _plain(cfg: Any) -> Any:
    return OmegaConf.to_container(cfg, resolve=True) if isinstance(cfg, DictConfig) else cfg


def settings_of(pcfg: Mapping | DictConfig, seed: int) -> MCTSSettings:
    """The config's engine settings as an :class:`MCTSSettings` with ``seed``."""
    raw = _plain(pcfg.get("settings")) or {}
    if isinstance(raw, MCTSSettings):
        return replace(raw, seed=seed)
    unknown = set(raw) - _SETTING_NAMES
    if unknown:
        raise ValueError(f"planner {pcfg.get('name')!r}: unknown settings {sorted(unknown)}")
    return MCTSSettings(**{**raw, "seed": seed})


def factory_target(pcfg: Mapping | DictConfig):
    """The factory callable named by ``pcfg.factory._target_``."""
    spec = pcfg.get("factory")
    if not spec or "_target_" not in spec:
        raise ValueError(
            f"planner {pcfg.get('name')!r} has no factory._target_ (a callable make(problem, seed, settings, **kwargs))"
        )
    return get_method(spec["_target_"])


def uses_budget(pcfg: Mapping | DictConfig) -> bool:
    """False for budgetless factories (fixed policies, the exact solver)."""
    return getattr(factory_target(pcfg), "uses_budget", True)


def has_guard(pcfg: Mapping | DictConfig) -> bool:
    """Whether the config's factory carries a size guard (:func:`hybridsa.planners.make.guarded`)."""
    return getattr(factory_target(pcfg), "fits", None) is not None


def unfit_reason(pcfg: Mapping | DictConfig, problem: Problem) -> str | None:
    """Why the planner of ``pcfg`` cannot run on ``problem`` (its factory's size guard, called with the factory's
    keyword arguments as configured), or None: it fits, or its factory has no guard."""
    guard = getattr(factory_target(pcfg), "fits", None)
    if guard is None:
        return None
    spec = dict(_plain(pcfg["factory"]))
    spec.pop("_target_")
    return guard(problem, **spec)


def build_planner(pcfg: Mapping | DictConfig, problem: Problem, seed: int, **runtime):
    """Build the planner of config ``pcfg`` for ``problem`` with its own ``seed``.

    Args:
        pcfg: a planner config (``name``, ``settings``, ``factory``; see PlannerConfig).
        problem: the Problem the planner acts in.
        seed: the planner's seed (it replaces ``settings.seed``).
        runtime: extra keyword arguments for the factory that are objects, not config (e.g. the
            network weights self-play hands to guided search).

    Returns:
        a Planner (``plan``, ``advance``, ``reset``).
    """
    target = factory_target(pcfg)
    spec = dict(_plain(pcfg["factory"]))
    spec.pop("_target_")
    kwargs = instantiate(OmegaConf.create(spec), _convert_="all") if spec else {}
    return target(problem=problem, seed=seed, settings=settings_of(pcfg, seed), **kwargs, **runtime)


def planner_belief(pcfg: Mapping | DictConfig, problem: Problem, seed: int = 0):
    """The planner's own belief: ``pcfg.belief`` called with ``problem=`` and ``seed=`` (None: the prior)."""
    spec = pcfg.get("belief")
    if spec is None:
        return problem.prior
    spec = dict(_plain(spec))
    target = get_method(spec.pop("_target_"))
    kwargs = instantiate(OmegaConf.create(spec), _convert_="all") if spec else {}
    return target(problem=problem, seed=seed, **kwargs)
