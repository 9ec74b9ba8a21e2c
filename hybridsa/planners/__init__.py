"""Planners: the search (``search/``: both engines, their plug-ins and the searches built on them), exact and
model-based solvers (``solvers/``) and the baselines (``baselines/``); ``make.py`` holds the constructors that planner
configs name (``factory._target_``).

The modules moved here from one flat folder.  Their old names (``hybridsa.planners.mcts``,
``hybridsa.planners.compiled.kernel``, ``hybridsa.planners.factory.mcts`` in a config, ...) still import, with a
DeprecationWarning naming the new one, until the next release: :class:`_MovedModules` maps them.
"""

from __future__ import annotations

import importlib
import importlib.abc
import importlib.util
import sys
import warnings

#: old module under hybridsa.planners -> its new name under hybridsa.planners
MOVED = {
    "mcts": "search.mcts",
    "tree": "search.tree",
    "selection": "search.selection",
    "plugins": "search.plugins",
    "evaluators": "search.evaluators",
    "value_leaf": "search.value_leaf",
    "theta_leaf": "search.theta_leaf",
    "goal_distance": "search.goal_distance",
    "policy_table": "search.policy_table",
    "bidding": "search.bidding",
    "compiled": "search.compiled",
    "exact": "solvers.exact",
    "value_iteration": "solvers.value_iteration",
    "qmdp": "solvers.qmdp",
    "autonomy": "solvers.autonomy",
    "mdp_baselines": "baselines.mdp_baselines",
    "theta_baselines": "baselines.theta_baselines",
    "drift_references": "baselines.drift_references",
    "whittle": "baselines.whittle",
    "policies": "baselines.policies",
    "factory": "make",
}
_PREFIX = __name__ + "."


def new_name(fullname: str) -> str | None:
    """The module an old name now is (``hybridsa.planners.compiled.kernel`` -> ``...search.compiled.kernel``), or
    None when the name did not move."""
    if not fullname.startswith(_PREFIX):
        return None
    head, dot, rest = fullname[len(_PREFIX) :].partition(".")
    return _PREFIX + MOVED[head] + dot + rest if head in MOVED else None


class _Alias(importlib.abc.Loader):
    def __init__(self, target: str):
        self.target = target

    def create_module(self, spec):
        return importlib.import_module(self.target)  # the module itself: one object under both names

    def exec_module(self, module) -> None:
        pass


class _MovedModules(importlib.abc.MetaPathFinder):
    """Finds an old module name (last on ``sys.meta_path``: only names no file answers) and hands over the new."""

    def find_spec(self, fullname, path, target=None):
        new = new_name(fullname)
        if new is None:
            return None
        warnings.warn(
            f"{fullname} moved to {new}; the old name works until the next release", DeprecationWarning, stacklevel=2
        )
        return importlib.util.spec_from_loader(fullname, _Alias(new))


if not any(isinstance(f, _MovedModules) for f in sys.meta_path):
    sys.meta_path.append(_MovedModules())
