"""Results memoised per model object: the one idiom for what is derived from a model alone.

The runner builds fresh planners for every episode; what they derive from the model alone (an MDP
solution, goal distances, its lowering, a domain's companion model) is the same each time. Models are not mutated after construction, and
the cache holds them weakly, so an entry lives as long as its model.
"""

from __future__ import annotations

import weakref
from collections.abc import Callable, Hashable

_CACHE: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def per_model(model, key: Hashable, compute: Callable):
    """``compute()`` once per ``(model, key)``; a model that cannot be weakly referenced is not cached."""
    try:
        table = _CACHE.setdefault(model, {})
    except TypeError:
        return compute()
    if key not in table:
        table[key] = compute()
    return table[key]


def cached(model, key: Hashable, default=None):
    """What :func:`per_model` holds for ``(model, key)``, without computing it (``default`` when nothing is)."""
    try:
        return _CACHE.get(model, {}).get(key, default)
    except TypeError:
        return default
