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
VALUE_TOGO     a per-search table               ``values[s, min(depth_left, V - 1)]``
NET_TOGO       a lazy per-search table          the same, each entry computed on first read
THETA_VALUE    SampledThetaValue                ``V*_θ(s)`` of the simulation's θ, interpolated
                                                multilinearly in ``values (S, g^D)`` on a grid
=============  ===============================  ===============================================

``VALUE_TOGO`` is the protocol for evaluators whose table changes with each search (the frozen-belief
network leaf, hybridsa/learn/root_leaf.py): ``evaluator.compiled_values(lowered)`` returns the
``(S, V)`` table for the coming search, and the planner re-lowers the evaluator after calling its
``start_search`` hook at every ``plan``.  Such an evaluator may also give ``compiled_prior(lowered)``,
the PUCT prior ``(S, K, A)`` by state, steps left (capped at K - 1) and legal slot, which the kernel
uses in place of the uniform one (None: uniform).

One evaluator type for all kinds (placeholders of the same types fill the unused fields): the kernel branches on
``kind`` at the leaf, once per simulation.

``NET_TOGO`` is the lazy form of the frozen-belief table: ``evaluator.compiled_net(lowered)`` returns a
:class:`~hybridsa.planners.search.compiled.net.LazyNetTable`, whose ``values`` are NaN until the kernel first reads
an entry and computes it (and the prior with it) from the net's first-layer parts
(:func:`~hybridsa.planners.search.compiled.net.fill_entry`).  Why: a search of a hundred simulations reads a few dozen
of the hundreds of entries an eager table computes (uav_continuous_wide: 265), and computing them was most of a
guided decision's cost outside the search.

The compiled twins run inside the kernel's one step loop (hybridsa/planners/search/compiled/kernel.py
says why): a rollout is the same walk as the tree descent with another action rule.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit

from hybridsa.planners.search.compiled.net import NO_NET

RANDOM, POLICY, VALUE, GOAL, VALUE_TOGO, NET_TOGO, THETA_VALUE = 0, 1, 2, 3, 4, 5, 6
#: the unused tables of a kind (never read)
_ONES_F, _ONES_I = np.zeros((1, 1)), np.zeros((1, 1), dtype=np.int64)


class LoweredEvaluator(NamedTuple):
    kind: int
    values: np.ndarray
    policy: np.ndarray
    cost: float
    #: PUCT prior per (state, steps left, legal slot), shape (S, K, A); (1, 1, 1) for none (uniform)
    prior: np.ndarray = np.zeros((1, 1, 1))
    #: NET_TOGO: LazyNetTable.arrays() (hybridsa/planners/search/compiled/net.py); placeholders of the same types otherwise
    net: tuple = NO_NET


def kernel_array(a, dtype=np.float64) -> np.ndarray:
    """``a`` as a C-contiguous, writable array of ``dtype``: a copy only when ``a`` is read-only or not already so.

    Why: numba types a read-only array as another type, and the kernel's one signature writes into the
    evaluator's tables on its lazy path (:func:`~hybridsa.planners.search.compiled.net.fill_entry`), so a read-only
    table (the memoised θ-free value leaf, hybridsa/planners/search/value_leaf.py) failed to type in the first
    decision.  The copy also keeps the kernel from ever writing into a table a memo shares.
    """
    out = np.ascontiguousarray(a, dtype=dtype)
    return out if out.flags.writeable else out.copy()


def lower_net_table(lazy) -> LoweredEvaluator:
    """The NET_TOGO evaluator of a :class:`~hybridsa.planners.search.compiled.net.LazyNetTable` (its arrays, not copies:
    the table updates them in place between searches, so the result stays valid for the table's life)."""
    return LoweredEvaluator(NET_TOGO, lazy.values, _ONES_I, 0.0, lazy.prior, lazy.arrays())


def lower_evaluator(evaluator, lowered) -> LoweredEvaluator | None:
    """The compiled twin a *bound* evaluator declares (``evaluator.lower``, hybridsa/planners/search/plugins.py), or None.

    Args:
        evaluator: a LeafEvaluator already bound to the model (None: random rollout).
        lowered: the model's LoweredModel.
    """
    return random_twin() if evaluator is None else evaluator.lower(lowered)


def random_twin() -> LoweredEvaluator:
    """RandomRollout's: uniformly random legal actions for the steps left."""
    return LoweredEvaluator(RANDOM, _ONES_F, _ONES_I, 0.0)


def _fits(table: np.ndarray, lowered) -> bool:
    """Whether an ``(S,)`` or ``(S, X)`` table indexes ``lowered``'s states (and categorical hidden indices)."""
    S, X = lowered.num_states, lowered.num_hidden
    return table.shape[0] == S and (table.ndim == 1 or (table.shape[1] == X and lowered.hidden == "categorical"))


def policy_twin(table: np.ndarray, lowered) -> LoweredEvaluator | None:
    """PolicyTableRollout's: the actions ``table (S,) | (S, X)`` for the steps left (None: it does not fit)."""
    if not _fits(table, lowered):
        return None
    return LoweredEvaluator(POLICY, _ONES_F, kernel_array(table.reshape(lowered.num_states, -1), np.int64), 0.0)


def value_twin(V: np.ndarray, lowered) -> LoweredEvaluator | None:
    """ValueTable's: ``V (S,) | (S, X)`` at the leaf (None: it does not fit)."""
    if not _fits(V, lowered):
        return None
    return LoweredEvaluator(VALUE, kernel_array(V.reshape(lowered.num_states, -1)), _ONES_I, 0.0)


def goal_twin(distances, cost: float, lowered) -> LoweredEvaluator | None:
    """GoalDistance's: ``-cost * min(dist[s], steps left)`` (None: the distances are not ``lowered``'s states)."""
    S = lowered.num_states
    if len(distances) != S:
        return None
    return LoweredEvaluator(GOAL, kernel_array(np.reshape(distances, (S, 1))), _ONES_I, float(cost))


def togo_twin(V: np.ndarray, lowered, P: np.ndarray | None = None) -> LoweredEvaluator:
    """A per-search table by steps left (VALUE_TOGO): ``V (S, K)`` at the leaf, ``V[s, min(steps left, K - 1)]``, and
    optionally the PUCT prior ``P (S, K, A)`` by state, steps left and legal slot (None: uniform).

    Raises:
        ValueError: a table of another shape (naming it).
    """
    S = lowered.num_states
    V = kernel_array(V)
    if V.ndim != 2 or V.shape[0] != S or V.shape[1] < 1:
        raise ValueError(f"a VALUE_TOGO table must have shape ({S}, K >= 1), got {V.shape}")
    if P is None:
        return LoweredEvaluator(VALUE_TOGO, V, _ONES_I, 0.0)
    P = kernel_array(P)
    if P.ndim != 3 or P.shape[0] != S or P.shape[2] != lowered.num_actions:
        raise ValueError(f"a VALUE_TOGO prior must have shape ({S}, K, {lowered.num_actions}), got {P.shape}")
    return LoweredEvaluator(VALUE_TOGO, V, _ONES_I, 0.0, P)


def theta_value_twin(grid_values: np.ndarray, lowered) -> LoweredEvaluator | None:
    """SampledThetaValue's: ``grid_values (S, g^D)``, V*_θ at the grid points (hybridsa/planners/search/theta_leaf.py), read
    at the simulation's θ (None: the model's hidden part is not θ of D parameters, or the table does not fit)."""
    S, D = lowered.num_states, lowered.theta_dim
    if lowered.hidden != "theta" or D < 1 or grid_values.ndim != 2 or grid_values.shape[0] != S:
        return None
    g = round(grid_values.shape[1] ** (1.0 / D))
    if g < 2 or g**D != grid_values.shape[1]:
        return None
    return LoweredEvaluator(THETA_VALUE, kernel_array(grid_values), _ONES_I, 0.0)


@njit(cache=True)
def grid_value(values, s, theta):
    """``values[s]`` (g^D grid values, C order: the last parameter fastest, points ``k / (g - 1)``) interpolated
    multilinearly at ``theta`` (D,) in [0, 1]^D; the same sum as :func:`hybridsa.planners.search.theta_leaf.grid_interpolate`."""
    D = theta.shape[0]
    g = 2
    while g**D < values.shape[1]:
        g += 1
    total = 0.0
    for corner in range(1 << D):
        w, idx, stride = 1.0, 0, 1
        for d in range(D - 1, -1, -1):
            t = min(max(theta[d], 0.0), 1.0) * (g - 1)
            i0 = min(int(t), g - 2)
            f = t - i0
            bit = (corner >> d) & 1
            w *= f if bit else 1.0 - f
            idx += (i0 + bit) * stride
            stride *= g
        total += w * values[s, idx]
    return total
