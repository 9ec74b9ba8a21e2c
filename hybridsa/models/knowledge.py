"""Domain knowledge for the search: Silver & Veness's (2010) *legal* and *preferred* action sets (POMCP's
knowledge levels), as a contract that both search engines lower and that no engine specialises.

POMCP (simulator.cpp, ``Prior`` and ``SelectRandom``) sets a knowledge level for the tree and one for rollouts:

=============  =========================================  ==============================================
level          in the tree (at a node's expansion)        in rollouts
=============  =========================================  ==============================================
``pure``       every model action starts at n = 0, q = 0  uniform over the model's actions
``legal``      legal actions start at n = 0, q = 0; the   uniform over the legal actions
               others are never chosen
``preferred``  as legal, and preferred actions start at   uniform over the preferred actions, else over
               n = ``prior_count``, q = ``prior_value``   the legal ones
=============  =========================================  ==============================================

A domain says which actions are legal and preferred from its observable state ``s`` and a few integer
**counters**, a function of the history (RockSample: per rock the net count of good minus bad readings, the readings
taken, whether it is collected or certain; Tag: the last action and whether the last observation showed the
opponent).  Why counters: the engines carry no history, and a history's counters are a fold of one affine update per
step, ``c[k] <- keep * c[k] + add`` by (action, observation id) -- a sparse table the compiled kernel reads with no
domain code (:meth:`ActionKnowledge.lower`).  The planner keeps the real history's counters (``initial`` at reset,
``step`` at each real step); each simulation copies them and updates its copy at every simulated step.

The rule itself is domain code: :meth:`ActionKnowledge.levels` for the Python engine and, for the compiled one, an
implementation of :func:`action_levels` for the domain's rule type, registered with ``numba.extending.overload``
in the domain's module (numba picks it by the type of the rule NamedTuple the knowledge lowers to).

Levels of an action (``levels`` and ``action_levels``): 0 illegal, 1 legal, 2 preferred.  An action the model
does not allow in ``s`` must be 0.

A preferred slot's prior count is part of its visit count, as in POMCP (its value is the running mean over
``prior_count`` pseudo-returns of ``prior_value`` and the real ones): ``PlanResult.visits`` of such a root action
include it.  numba's cache keys the compiled loop on kernel.py alone: after editing a domain's ``action_levels``
implementation, clear ``hybridsa/planners/search/compiled/__pycache__`` (or touch kernel.py).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any, NamedTuple

import numpy as np

#: the knowledge levels of the tree and of rollouts, by name
LEVELS = {"pure": 0, "legal": 1, "preferred": 2}
ILLEGAL, LEGAL, PREFERRED = 0, 1, 2


def action_levels(rule, s, counters, data, out):
    """The compiled rule's stub: write each action's level (0 illegal, 1 legal, 2 preferred) into ``out (A,)``
    int64 for observable state ``s`` and ``counters (K,)`` int64; return the number of preferred actions.

    ``rule`` is the domain's rule NamedTuple (scalars only: it picks the implementation), ``data`` its int64 array
    of constants (rock cells, neighbours).  Each domain registers its implementation with
    ``numba.extending.overload(action_levels)``; this Python body only runs when none matches.
    """
    raise NotImplementedError(f"no compiled knowledge rule is registered for {type(rule).__name__}")


class LoweredKnowledge(NamedTuple):
    """What the kernel reads of a knowledge (hybridsa/planners/search/compiled/kernel.py), by position.

    Shapes (A actions, Z observation ids, E update entries, K counters):

    ============  ===========  ========  =====================================================================
    field         shape        dtype     meaning
    ============  ===========  ========  =====================================================================
    rule          NamedTuple   scalars   the domain's rule type (it picks ``action_levels``' implementation)
    data          (R, C)       int64     the rule's constants
    upd_start     (A * Z + 1)  int64     the update entries of (a, o): ``upd_start[a * Z + o] ..`` (CSR)
    upd_index     (E,)         int64     the counter an entry updates
    upd_keep      (E,)         int64     its factor (0: set; 1: add)
    upd_add       (E,)         int64     its increment
    counters      (K,)         int64     the root's counters (the real history's; set at each plan)
    prior_count   ()           int64     n of a preferred slot at expansion
    prior_value   ()           float64   q of a preferred slot at expansion
    tree          ()           int64     the tree's level (LEVELS)
    rollout       ()           int64     the rollouts' level (LEVELS)
    ============  ===========  ========  =====================================================================
    """

    rule: Any
    data: np.ndarray
    upd_start: np.ndarray
    upd_index: np.ndarray
    upd_keep: np.ndarray
    upd_add: np.ndarray
    counters: np.ndarray
    prior_count: int
    prior_value: float
    tree: int
    rollout: int


def discount_horizon(discount: float, accuracy: float = 0.01) -> int:
    """The search horizon of POMCP's protocol: the first depth d with ``discount ** d < accuracy`` (90 at 0.95).

    POMCP's ``SIMULATOR::GetHorizon`` returns ``log(accuracy) / log(discount)`` (89.78 at 0.95), which its
    experiment truncates to 89; the depth at which γ^d first drops below 0.01 is 90 (γ^89 = 0.0104).
    """
    if not 0.0 < discount < 1.0:
        raise ValueError(f"a discount horizon needs 0 < discount < 1, got {discount}")
    if not 0.0 < accuracy < 1.0:
        raise ValueError(f"accuracy must lie in (0, 1), got {accuracy}")
    return math.floor(math.log(accuracy) / math.log(discount)) + 1


class ActionKnowledge:
    """One domain's legal and preferred actions (the module docstring); a domain subclasses it.

    Args:
        tree: the tree's level, "pure", "legal" or "preferred" (POMCP's ``treeknowledge`` 0, 1, 2).
        rollout: the rollouts' level (POMCP's ``rolloutknowledge``).
        prior_count: n of a preferred action at expansion (POMCP's ``SmartTreeCount``, 10).
        prior_value: q of a preferred action at expansion; None: the domain's :attr:`top_value` (POMCP's
            ``SmartTreeValue`` is a command-line setting, 1.0 by default).

    A subclass sets ``num_actions``, ``num_observations`` (observation ids), ``counter_names``,
    :attr:`top_value` and :attr:`reward_range`, and implements :meth:`initial`, :meth:`updates`,
    :meth:`legal`, :meth:`preferred` and :meth:`rule`.
    """

    num_actions: int
    num_observations: int
    counter_names: tuple[str, ...] = ()
    #: the default prior value of a preferred action: the largest one-step reward
    top_value: float = 1.0
    #: POMCP's ``RewardRange`` of the domain: its exploration constant under ``AutoExploration``
    reward_range: float = 1.0

    def __init__(self, tree: str = "preferred", rollout: str = "preferred", prior_count: int = 10, prior_value=None):
        for name, level in (("tree", tree), ("rollout", rollout)):
            if level not in LEVELS:
                raise ValueError(f"{name} knowledge must be one of {sorted(LEVELS)}, got {level!r}")
        if prior_count < 0:
            raise ValueError(f"prior_count must be >= 0, got {prior_count}")
        self.tree, self.rollout = LEVELS[tree], LEVELS[rollout]
        self.prior_count = int(prior_count)
        self.prior_value = float(self.top_value if prior_value is None else prior_value)
        self._table: list | None = None

    # ----- the domain's hooks -----
    def initial(self) -> list[int]:
        """The counters of the empty history, ``(K,)`` ints."""
        raise NotImplementedError

    def updates(self, a: int, o: int) -> Sequence[tuple[int, int, int]]:
        """The step ``(a, o)``'s update, ``[(counter k, keep, add)]``: ``c[k] <- keep * c[k] + add`` (o an id)."""
        raise NotImplementedError

    def legal(self, s, counters: Sequence[int]) -> tuple[int, ...]:
        """The legal actions in ``s`` after a history with ``counters`` (a subset of the model's), ascending."""
        raise NotImplementedError

    def preferred(self, s, counters: Sequence[int]) -> tuple[int, ...]:
        """The preferred actions (a subset of :meth:`legal`; may be empty), ascending."""
        raise NotImplementedError

    def rule(self) -> tuple[Any, np.ndarray]:
        """``(rule NamedTuple of scalars, data int64 array)``: the compiled twin of :meth:`legal` and
        :meth:`preferred`, whose ``action_levels`` implementation the domain registers."""
        raise NotImplementedError

    # ----- shared by both engines -----
    def observation_id(self, o) -> int:
        """The observation id of the model's observation ``o`` (the domains here observe ids already)."""
        return int(o)

    def update_table(self) -> list[list[tuple]]:
        """``table[a][o]``: the update of every (action, observation id), built once."""
        if self._table is None:
            self._table = [
                [
                    tuple((int(k), int(kp), int(ad)) for k, kp, ad in self.updates(a, o))
                    for o in range(self.num_observations)
                ]
                for a in range(self.num_actions)
            ]
        return self._table

    def step(self, counters: list[int], a: int, o) -> list[int]:
        """``counters`` after the step ``(a, o)``, updated in place (and returned)."""
        for k, keep, add in self.update_table()[a][self.observation_id(o)]:
            counters[k] = keep * counters[k] + add
        return counters

    def counters_after(self, history: Sequence[tuple[int, Any]]) -> list[int]:
        """The counters of a history ``[(a, o), ...]``."""
        c = list(self.initial())
        for a, o in history:
            self.step(c, a, o)
        return c

    def levels(self, s, counters: Sequence[int]) -> list[int]:
        """Each action's level, ``(A,)`` of 0 illegal, 1 legal, 2 preferred (the Python twin of ``action_levels``)."""
        out = [ILLEGAL] * self.num_actions
        for a in self.legal(s, counters):
            out[a] = LEGAL
        for a in self.preferred(s, counters):
            out[a] = PREFERRED
        return out

    def rollout_actions(self, s, counters: Sequence[int]) -> tuple[int, ...] | None:
        """The actions a rollout draws from uniformly: the preferred ones (rollout level "preferred", when there are
        any), else the legal ones; None at level "pure" (the model's own actions)."""
        if self.rollout == LEVELS["pure"]:
            return None
        if self.rollout == LEVELS["preferred"]:
            pref = self.preferred(s, counters)
            if pref:
                return tuple(pref)
        return tuple(self.legal(s, counters))

    def lower(self, counters: Sequence[int]) -> LoweredKnowledge:
        """The kernel's twin with root ``counters`` (the CSR update table is built once and shared)."""
        if getattr(self, "_csr", None) is None:
            table = self.update_table()
            start, idx, keep, add = [0], [], [], []
            for a in range(self.num_actions):
                for o in range(self.num_observations):
                    for k, kp, ad in table[a][o]:
                        idx.append(k)
                        keep.append(kp)
                        add.append(ad)
                    start.append(len(idx))
            rule, data = self.rule()
            i64 = lambda v: np.asarray(v, dtype=np.int64)
            self._csr = (rule, np.ascontiguousarray(data, dtype=np.int64), i64(start), i64(idx), i64(keep), i64(add))
        rule, data, start, idx, keep, add = self._csr
        return LoweredKnowledge(
            rule,
            data,
            start,
            idx,
            keep,
            add,
            np.asarray(counters, dtype=np.int64),
            self.prior_count,
            self.prior_value,
            self.tree,
            self.rollout,
        )
