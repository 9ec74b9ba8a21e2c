"""Compiled twins of the leaf evaluators, and the lowering of the Python ones.

A lowered evaluator is the tuple ``ev = (kind, values (S, V) float64, policy (S, P) int64,
cost float)``; the unused arrays of a kind are (1, 1) placeholders.  ``V``/``P`` is X when the
table is indexed by the hidden index too, else 1.

=============  ===============================  ===============================================
kind           Python evaluator                 leaf value
=============  ===============================  ===============================================
RANDOM         RandomRollout                    uniformly random legal actions, depth_left steps
POLICY         PolicyTableRollout               ``policy[s, x]`` actions, depth_left steps
VALUE          ValueTable                       ``values[s, x]`` (0 when depth_left <= 0)
GOAL           GoalDistance                     ``-cost * min(dist[s], depth_left)``
VALUE_TOGO     any with ``compiled_values``     ``values[s, min(depth_left, V - 1)]``
NET_TOGO       any with ``compiled_net``        the same, each entry computed on first read
GUIDED         (guided search, guided.py)       the network at the new node's belief (guided_leaf.py)
=============  ===============================  ===============================================

``VALUE_TOGO`` is the protocol for evaluators whose table changes with each search (the frozen-belief
network leaf, hybridsa/learn/root_leaf.py): ``evaluator.compiled_values(lowered)`` returns the
``(S, V)`` table for the coming search, and the planner re-lowers the evaluator after calling its
``start_search`` hook at every ``plan``.  Such an evaluator may also give ``compiled_prior(lowered)``,
the PUCT prior ``(S, K, A)`` by state, steps left (capped at K - 1) and legal slot, which the kernel
uses in place of the uniform one (None: uniform).

One evaluator type for all kinds (placeholders of the same types fill the unused fields) means one compiled loop
for every search: the kernel branches on ``kind`` at the leaf, once per simulation.

``NET_TOGO`` is the lazy form of the frozen-belief table: ``evaluator.compiled_net(lowered)`` returns a
:class:`~hybridsa.planners.compiled.net.LazyNetTable`, whose ``values`` are NaN until the kernel first reads
an entry and computes it (and the prior with it) from the net's first-layer parts
(:func:`~hybridsa.planners.compiled.net.fill_entry`).  Why: a search of a hundred simulations reads a few dozen
of the hundreds of entries an eager table computes (uav_continuous_wide: 265), and computing them was most of a
guided decision's cost outside the search.

The compiled twins run inside the kernel's one step loop (hybridsa/planners/compiled/kernel.py
says why): a rollout is the same walk as the tree descent with another action rule.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from hybridsa.planners.compiled.guided_leaf import NO_GUIDE, LoweredGuide
from hybridsa.planners.compiled.net import NO_NET

#: the kinds; the kernel tests ``kind <= POLICY`` for the rollout evaluators, so RANDOM and POLICY stay 0 and 1
RANDOM, POLICY, VALUE, GOAL, VALUE_TOGO, NET_TOGO, GUIDED = 0, 1, 2, 3, 4, 5, 6
_NO_POLICY = np.zeros((1, 1), dtype=np.int64)  # the policy placeholder of a NET_TOGO evaluator (never read)


class LoweredEvaluator(NamedTuple):
    kind: int
    values: np.ndarray
    policy: np.ndarray
    cost: float
    #: PUCT prior per (state, steps left, legal slot), shape (S, K, A); (1, 1, 1) for none (uniform)
    prior: np.ndarray = np.zeros((1, 1, 1))
    #: NET_TOGO: LazyNetTable.arrays() (hybridsa/planners/compiled/net.py); placeholders of the same types otherwise
    net: tuple = NO_NET
    #: GUIDED: the network, its memo and counters (guided_leaf.LoweredGuide); placeholders of the same types otherwise
    guide: LoweredGuide = NO_GUIDE


def kernel_array(a, dtype=np.float64) -> np.ndarray:
    """``a`` as a C-contiguous, writable array of ``dtype``: a copy only when ``a`` is read-only or not already so.

    Why: numba types a read-only array as another type, and the kernel's one signature writes into the
    evaluator's tables on its lazy path (:func:`~hybridsa.planners.compiled.net.fill_entry`), so a read-only
    table (the memoised θ-free value leaf, hybridsa/planners/value_leaf.py) failed to type in the first
    decision.  The copy also keeps the kernel from ever writing into a table a memo shares.
    """
    out = np.ascontiguousarray(a, dtype=dtype)
    return out if out.flags.writeable else out.copy()


def lower_net_table(lazy) -> LoweredEvaluator:
    """The NET_TOGO evaluator of a :class:`~hybridsa.planners.compiled.net.LazyNetTable` (its arrays, not copies:
    the table updates them in place between searches, so the result stays valid for the table's life)."""
    return LoweredEvaluator(NET_TOGO, lazy.values, _NO_POLICY, 0.0, lazy.prior, lazy.arrays())


def lower_evaluator(evaluator, model, lowered) -> LoweredEvaluator | None:
    """The compiled form of a *bound* Python evaluator, or None when it has none.

    Args:
        evaluator: a LeafEvaluator already bound to ``model`` (None: random rollout).
        lowered: ``model.lower()``.
    """
    from hybridsa.planners.evaluators import RandomRollout, ValueTable
    from hybridsa.planners.goal_distance import GoalDistance
    from hybridsa.planners.policy_table import PolicyTableRollout

    if getattr(evaluator, "needs_belief", False):
        return None
    lazy_fn = getattr(evaluator, "compiled_net", None)
    if lazy_fn is not None:  # first: it is re-lowered at every search
        lazy = lazy_fn(lowered)
        if lazy is not None:
            return lower_net_table(lazy)
    S, X = lowered.num_states, lowered.num_hidden
    ones_f, ones_i = np.zeros((1, 1)), np.zeros((1, 1), dtype=np.int64)
    table_fn = getattr(evaluator, "compiled_values", None)
    if table_fn is not None:
        V = table_fn(lowered)
        if V is None:
            return None
        V = kernel_array(V)
        if V.ndim != 2 or V.shape[0] != S or V.shape[1] < 1:
            raise ValueError(f"compiled_values must have shape ({S}, V >= 1), got {V.shape}")
        prior_fn = getattr(evaluator, "compiled_prior", None)
        P = prior_fn(lowered) if prior_fn is not None else None
        if P is None:
            return LoweredEvaluator(VALUE_TOGO, V, ones_i, 0.0)
        P = kernel_array(P)
        if P.ndim != 3 or P.shape[0] != S or P.shape[2] != lowered.num_actions:
            raise ValueError(f"compiled_prior must have shape ({S}, K, {lowered.num_actions}), got {P.shape}")
        return LoweredEvaluator(VALUE_TOGO, V, ones_i, 0.0, P)
    # Exact types only: a subclass may override evaluate() with anything.
    kind = type(evaluator)
    if evaluator is None or kind is RandomRollout:
        return LoweredEvaluator(RANDOM, ones_f, ones_i, 0.0)
    if kind is PolicyTableRollout:
        table = evaluator.table
        if table.shape[0] != S or (table.ndim == 2 and (table.shape[1] != X or lowered.hidden != "categorical")):
            return None
        return LoweredEvaluator(POLICY, ones_f, kernel_array(table.reshape(S, -1), np.int64), 0.0)
    if kind is ValueTable:
        V = evaluator.V
        if V.shape[0] != S or (V.ndim == 2 and (V.shape[1] != X or lowered.hidden != "categorical")):
            return None
        return LoweredEvaluator(VALUE, kernel_array(V.reshape(S, -1)), ones_i, 0.0)
    if kind is GoalDistance:
        dist = evaluator.distances
        if dist is None or len(dist) != S:
            return None
        return LoweredEvaluator(GOAL, kernel_array(np.reshape(dist, (S, 1))), ones_i, evaluator.cost)
    return None
