"""Validation of composed configs: budgets and numeric ranges, checked before anything runs.

Hydra's structured schemas check types at composition (``eval.episodes=abc`` fails there); they
cannot check ranges or the budget's union type (int simulations | float seconds | list of them).
Those rules live in the schema dataclasses as field metadata, and :func:`validate_config` checks
them right after composition in every entry point, before a problem or planner is built:

* ``{"ge": x}``, ``{"gt": x}``, ``{"le": x}``, ``{"lt": x}``: numeric bounds;
* ``{"choices": (...)}``: one of the listed values;
* ``{"budget": True}``: a budget (see :func:`parse_budget`); None is allowed where the field's
  default is None (a baseline that follows the main planner's budgets);
* ``{"finite": True}``: every float in the field's value (a whole subtree: a planner's settings,
  factory and belief) is finite; ``exploration=inf`` or ``prior_mix=nan`` would run, meaninglessly.

A numeric bound also refuses inf and nan (``inf >= 0`` holds, but no setting means it).

Every error names the full key, e.g. ``planner.budget: -5 is not a budget ...``.
"""

from __future__ import annotations

import dataclasses
import math
import warnings
from typing import Any

from omegaconf import DictConfig, ListConfig, OmegaConf


class ConfigError(ValueError):
    """A composed config breaks a rule of its schema; the message names the key."""


#: The largest budgets accepted: one hour per decision (a float budget is seconds: ``planner.budget=1e9``
#: is 10^9 seconds, a run that never ends) and 10^9 simulations per decision (hours per decision at the
#: engines' 10^5-10^6 simulations per second; the seed's largest protocol is 3 x 10^6).
MAX_BUDGET_SECONDS = 3600.0
MAX_BUDGET_SIMULATIONS = 10**9


def parse_budget(value: Any, key: str) -> list[int | float]:
    """The budgets a config value stands for: an int (simulations), a float (seconds) or a list.

    Args:
        value: the config value (a list sweeps).
        key: the dotted key, for the error message.

    Returns:
        the budgets as a non-empty list (a scalar gives a list of one).

    Raises:
        ConfigError: a non-numeric, bool, zero, negative, non-finite or empty value, or one above
            :data:`MAX_BUDGET_SECONDS` / :data:`MAX_BUDGET_SIMULATIONS`, naming ``key``.
    """
    if isinstance(value, ListConfig | list | tuple):
        items = list(value)
        if not items:
            raise ConfigError(f"{key}: an empty list is not a budget")
        return [parse_budget(v, f"{key}[{i}]")[0] for i, v in enumerate(items)]
    hint = "an int (simulations per decision), a float (seconds per decision) or a list of them"
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ConfigError(f"{key}: {value!r} is not a budget; expected {hint}")
    if isinstance(value, int) and value < 1:
        raise ConfigError(f"{key}: {value} simulations is not a budget; it must be >= 1")
    if isinstance(value, float) and not (math.isfinite(value) and value > 0):
        raise ConfigError(f"{key}: {value} seconds is not a budget; it must be > 0")
    if isinstance(value, int) and value > MAX_BUDGET_SIMULATIONS:
        raise ConfigError(
            f"{key}: {value} simulations per decision is above the ceiling of {MAX_BUDGET_SIMULATIONS:.0e}"
        )
    if isinstance(value, float) and value > MAX_BUDGET_SECONDS:
        raise ConfigError(
            f"{key}: {value} seconds per decision is above the ceiling of {MAX_BUDGET_SECONDS:.0f} s "
            "(1 hour); a float budget is seconds (an int is simulations)"
        )
    return [value]


_BOUNDS = {
    "ge": (lambda v, b: v >= b, ">="),
    "gt": (lambda v, b: v > b, ">"),
    "le": (lambda v, b: v <= b, "<="),
    "lt": (lambda v, b: v < b, "<"),
}


def _check_finite(value: Any, key: str) -> None:
    """Refuse a non-finite float anywhere in ``value`` (a config subtree), naming its key."""
    if isinstance(value, DictConfig):
        for name in value:
            if not OmegaConf.is_missing(value, name):
                _check_finite(value[name], f"{key}.{name}")
    elif isinstance(value, ListConfig):
        for i, item in enumerate(value):
            _check_finite(item, f"{key}[{i}]")
    elif isinstance(value, float) and not math.isfinite(value):
        raise ConfigError(f"{key}: {value!r} is not a finite number")


def _check_field(value: Any, meta: dict, key: str, default: Any) -> None:
    if meta.get("finite"):
        _check_finite(value, key)
    if "choices" in meta and value not in meta["choices"]:
        raise ConfigError(f"{key}: {value!r} is not one of {list(meta['choices'])}")
    if meta.get("budget"):
        if value is None and default is None:
            return
        parse_budget(value, key)
        return
    bounded = any(name in meta for name in _BOUNDS)
    if bounded and isinstance(value, float) and not math.isfinite(value):
        raise ConfigError(f"{key}: {value!r} is not a finite number")
    for name, (ok, sign) in _BOUNDS.items():
        if (
            name in meta
            and value is not None
            and (isinstance(value, bool) or not isinstance(value, int | float) or not ok(value, meta[name]))
        ):
            raise ConfigError(f"{key}: {value!r} is out of range; it must be {sign} {meta[name]}")


def validate_config(cfg: DictConfig, prefix: str = "") -> None:
    """Check every field rule of the structured schemas under ``cfg`` (recursively).

    Raises:
        ConfigError: the first broken rule, naming the key.
    """
    if isinstance(cfg, DictConfig):
        kind = OmegaConf.get_type(cfg)
        rules = {f.name: f for f in dataclasses.fields(kind)} if dataclasses.is_dataclass(kind) else {}
        for name in cfg:
            key = f"{prefix}{name}"
            if OmegaConf.is_missing(cfg, name):
                continue
            value = cfg[name]
            f = rules.get(name)
            if f is not None and f.metadata.get("renamed") and value is not None:
                _warn_renamed(value, cfg, prefix)
            elif f is not None and f.metadata:
                default = f.default if f.default is not dataclasses.MISSING else None
                _check_field(value, dict(f.metadata), key, default)
            if isinstance(value, DictConfig | ListConfig):
                validate_config(value, f"{key}.")
    elif isinstance(cfg, ListConfig):
        for i, value in enumerate(cfg):
            if isinstance(value, DictConfig | ListConfig):
                validate_config(value, f"{prefix[:-1]}[{i}].")


def _warn_renamed(old: str, cfg: DictConfig, prefix: str) -> None:
    """A config chosen by its old name (a shim file whose ``renamed_from`` is ``old``): say the new name, which is
    the config's ``name`` (a planner config's file name is its results label)."""
    where = prefix[:-1] or "the config"
    warnings.warn(
        f"{where}: planner config '{old}' is renamed '{cfg.get('name')}'; its results are labelled "
        f"'{cfg.get('name')}'. Use the new name: the old one goes in the next release.",
        FutureWarning,
        stacklevel=2,
    )


def rule(**meta) -> dict:
    """Field metadata for :func:`validate_config`: ``field(default=20, metadata=rule(ge=1))``."""
    return meta


def check_budgets(cfg: DictConfig) -> None:
    """Warn where a run compares at equal wall time with a simulations budget: ``eval.equal_total_time`` charges the
    real belief update to the next decision's seconds, which a simulations budget ignores.

    Why a warning: ``planner.budget=5`` is 5 simulations per decision, not 5 s, and an equal-time Ch.5 run with it
    finishes in seconds with every planner at 5 simulations; but a fixed simulation count is also how the
    behaviour snapshot replays those experiments deterministically, so it is not an error.
    """
    ev = cfg.get("eval") if isinstance(cfg, DictConfig) else None
    if ev is None or not ev.get("equal_total_time", False):
        return
    rows = {"planner": cfg.get("planner")} | {f"baselines.{k}": v for k, v in (cfg.get("baselines") or {}).items()}
    for key, pcfg in rows.items():
        if pcfg is None:
            continue
        budget = pcfg.get("budget")
        values = list(budget) if isinstance(budget, ListConfig | list | tuple) else [budget]
        for b in values:
            if isinstance(b, int) and not isinstance(b, bool):
                warnings.warn(
                    f"{key}.budget: {b} is {b} simulations per decision, but eval.equal_total_time compares at "
                    f"equal wall time: for seconds give a float ({float(b)!r})",
                    UserWarning,
                    stacklevel=2,
                )
                return


def check_domain(cfg: DictConfig) -> None:
    """Check the domain's factory arguments before a run writes anything: every mandatory one is given, and the
    inputs it reads are there and well formed.

    The factory (``domain.factory._target_``) may declare ``check_inputs(**kwargs) -> (argument, problem) | None``
    (:func:`hybridsa.io.cassandra.check_file_inputs`: the ``.pomdp`` file is read, so a malformed one is refused
    here, naming its line).  Why here: Hydra creates the run directory before the run builds the problem, so a
    missing or malformed file would otherwise leave an empty run directory behind.

    Raises:
        ConfigError: naming the key (``domain.factory.path``) and the problem.
    """
    from hydra.utils import get_method

    domain = cfg.get("domain")
    factory = domain.get("factory") if isinstance(domain, DictConfig) else None
    if not isinstance(factory, DictConfig):
        return
    name = domain.get("name", "?") if not OmegaConf.is_missing(domain, "name") else "?"
    for key in factory:
        if OmegaConf.is_missing(factory, key):
            raise ConfigError(
                f"domain.factory.{key}: missing; the domain {name!r} needs it (add domain.factory.{key}=...)"
            )
    if "_target_" not in factory:
        return
    try:
        target = get_method(factory._target_)
    except Exception as err:  # Hydra wraps what the import raised; the run would fail on it later, less clearly
        raise ConfigError(f"domain.factory._target_: cannot import {factory._target_!r}: {err}") from err
    check = getattr(target, "check_inputs", None)
    if check is None:
        return
    kwargs = OmegaConf.to_container(factory, resolve=True)
    kwargs.pop("_target_")
    bad = check(**kwargs)
    if bad is not None:
        key, problem = bad
        raise ConfigError(f"domain.factory.{key}: {problem}")


def check_planners(cfg: DictConfig) -> None:
    """Check that every planner row's factory takes the keyword arguments its config gives it, before a run writes
    anything.

    Why: a factory key left over from the planner a row replaced (``planner=random`` in an experiment whose main
    planner sets ``planner.factory.backend``) would reach the factory call inside an episode worker, as a
    ``TypeError`` after the run directory exists. A factory with ``**kwargs`` takes any key and is not checked here.

    Raises:
        ConfigError: naming the key (``planner.factory.backend``), the factory and what it takes.
    """
    import inspect

    from hydra.utils import get_method

    rows = {"planner": cfg.get("planner")} | {f"baselines.{k}": v for k, v in (cfg.get("baselines") or {}).items()}
    for key, pcfg in rows.items():
        factory = pcfg.get("factory") if isinstance(pcfg, DictConfig) else None
        if not isinstance(factory, DictConfig) or "_target_" not in factory:
            continue
        try:
            target = get_method(factory._target_)
        except Exception as err:  # Hydra wraps what the import raised
            raise ConfigError(f"{key}.factory._target_: cannot import {factory._target_!r}: {err}") from err
        params = inspect.signature(target).parameters
        if any(p.kind is inspect.Parameter.VAR_KEYWORD for p in params.values()):
            continue
        takes = sorted(set(params) - {"problem", "seed", "settings"})  # what build_planner passes itself
        extra = [name for name in factory if name != "_target_" and name not in takes]
        if extra:
            keys = ", ".join(f"{key}.factory.{name}" for name in extra)
            names = ", ".join(repr(name) for name in extra)
            removal = " ".join(f"'~{key}.factory.{name}'" for name in extra)
            raise ConfigError(
                f"{keys}: {factory._target_} takes no argument {names} (it takes {', '.join(takes) or 'none'}); "
                f"keys left from the planner this row replaced are removed with {removal}"
            )
