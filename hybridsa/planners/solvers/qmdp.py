"""QMDP (Littman, Cassandra & Kaelbling 1995): act on the belief with the values of the fully observable MDP.

Value iteration on the underlying MDP over the joint states ``n = s * X + x`` (the hidden part assumed seen),

    Q(n, a) = R(n, a) + gamma * sum_n' P(n' | n, a) W(n'),   V(n) = max over legal a of Q(n, a),

where ``W(n') = V(n')`` except that a next state that ends the episode (a terminal observable state of a
TabularPOMDP, a terminal hidden state of a SparsePOMDP) is worth 0; then, on a belief ``b`` over ``x`` at
observable state ``s``, the action ``argmax over legal a of sum_x b(x) Q(s * X + x, a)``.

QMDP assumes the state becomes known after one step, so it never acts to gain information for its own sake, and
``max_a sum_x b(x) Q(x, a)`` upper-bounds the Bayes-optimal value at ``b`` (at the same horizon).

Models: :class:`~hybridsa.models.pomdp.TabularPOMDP` (dense ``T`` viewed as (S*X*A, S*X); legal actions and
terminal observable states as the model gives them) and :class:`~hybridsa.models.sparse_pomdp.SparsePOMDP`
(its CSR ``T`` (X*A, X), one scipy matvec per sweep).  Beliefs: anything with ``probs`` (X,)
(:class:`~hybridsa.beliefs.CategoricalBelief`); a :class:`~hybridsa.beliefs.sparse_categorical.SparseCategoricalBelief`
is read on its support only.

Horizon: ``None`` solves the discounted infinite-horizon problem (discount < 1); an int ``H`` keeps
``Q_t`` for ``t = 1..H`` steps to go (backward induction), and a decision with ``t`` steps left uses ``Q_t``.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from hybridsa.models.memo import per_model
from hybridsa.models.pomdp import TabularPOMDP
from hybridsa.models.sparse_pomdp import SparsePOMDP
from hybridsa.types import PlanResult

#: Default limit of the Q tables' bytes (8 * H * N * A for H steps to go, N joint states, A actions).
MAX_BYTES = 2**30


class QMDPTooLarge(ValueError):
    """The Q tables of QMDP would exceed the byte limit (nothing was allocated)."""


@dataclass(frozen=True)
class QMDPValues:
    """The solved MDP.

    Attributes:
        Q: (N, A) for an infinite horizon, (H, N, A) with ``Q[t - 1]`` for t steps to go; N = S * X joint states
            ``s * X + x``; -inf where the action is illegal, 0 in terminal observable states.
        num_hidden: X.
        horizon: None (infinite) or H.
        iterations: sweeps performed.
        residual: the final max |V_k - V_(k-1)| (0 for a finite horizon).
    """

    Q: np.ndarray
    num_hidden: int
    horizon: int | None
    iterations: int
    residual: float

    def at(self, steps_to_go: int | None) -> np.ndarray:
        """The (N, A) table for ``steps_to_go`` decisions left (capped at H; None: H)."""
        if self.horizon is None:
            return self.Q
        t = self.horizon if steps_to_go is None else min(int(steps_to_go), self.horizon)
        if t < 1:
            raise ValueError(f"QMDP has no decision with {steps_to_go} steps to go")
        return self.Q[t - 1]


def mdp_arrays(model):
    """The underlying MDP of ``model``: ``(P (N*A, N) dense or CSR, R (N, A), stop (N,), legal (N, A), idle (N,))``.

    ``stop[n']``: entering n' ends the episode (its value is 0); ``idle[n]``: n is a terminal observable state,
    never acted in (its Q is 0, as :func:`hybridsa.planners.solvers.value_iteration.value_iteration` sets it).

    Raises:
        TypeError: a model that is not a TabularPOMDP or a SparsePOMDP.
    """
    if isinstance(model, SparsePOMDP):
        X, A = model.num_hidden, model.num_actions
        return model.T, model.R, model.terminal_hidden, np.ones((X, A), dtype=bool), np.zeros(X, dtype=bool)
    if isinstance(model, TabularPOMDP):
        S, X, A = model.num_states, model.num_hidden, model.num_actions
        stop = np.repeat(model.terminal, X)
        P = model.T.reshape(S * X * A, S * X)  # rows (s * X + x) * A + a, columns s' * X + x': a view
        return P, model.R.reshape(S * X, A), stop, np.repeat(model.legal, X, axis=0), stop
    raise TypeError(f"QMDP needs an explicit tabular POMDP (TabularPOMDP or SparsePOMDP), got {type(model).__name__}")


def q_bytes(model, horizon: int | None) -> int:
    """Bytes of the Q tables of :func:`solve_qmdp` (8 * max(H, 1) * N * A), computed before allocating."""
    N = model.num_states * model.num_hidden
    return 8 * max(1, horizon or 1) * N * model.num_actions


def solve_qmdp(
    model,
    horizon: int | None = None,
    epsilon: float = 1e-9,
    max_iterations: int = 100_000,
    max_bytes: int = MAX_BYTES,
) -> QMDPValues:
    """Value iteration (``horizon=None``) or backward induction over ``horizon`` steps on ``model``'s MDP.

    Args:
        model: a TabularPOMDP or a SparsePOMDP.
        horizon: None (discounted, infinite horizon: needs discount < 1) or H >= 1.
        epsilon: stop when max |V_k - V_(k-1)| < epsilon (infinite horizon).
        max_bytes: refuse (QMDPTooLarge) when the Q tables would need more.

    Raises:
        QMDPTooLarge: the tables exceed ``max_bytes``, naming the sizes.
        ValueError: an infinite horizon with discount 1, or a horizon < 1.
        RuntimeError: no convergence within ``max_iterations`` sweeps.
    """
    if horizon is not None and horizon < 1:
        raise ValueError(f"QMDP horizon must be >= 1 or None, got {horizon}")
    if horizon is None and model.discount >= 1.0:
        raise ValueError("QMDP with an infinite horizon needs discount < 1; pass a horizon (the episode's steps)")
    P, R, stop, legal, idle = mdp_arrays(model)  # first: refuses a model that is not tabular, allocating nothing big
    need = q_bytes(model, horizon)
    if need > max_bytes:
        N = model.num_states * model.num_hidden
        raise QMDPTooLarge(
            f"QMDP's Q tables ({max(1, horizon or 1)} x {N} states x {model.num_actions} actions) would need "
            f"{need / 2**20:.0f} MiB, over max_bytes = {max_bytes / 2**20:.0f} MiB"
        )
    N, A = R.shape
    gamma = float(model.discount)

    def backup(V: np.ndarray) -> np.ndarray:
        W = np.where(stop, 0.0, V)  # an episode that ends on entering n' collects nothing after it
        Q = R + gamma * np.asarray(P @ W).reshape(N, A)
        Q[~legal] = -np.inf
        Q[idle] = 0.0
        return Q

    V = np.zeros(N)
    if horizon is not None:
        Qs = np.empty((horizon, N, A))
        for t in range(horizon):
            Qs[t] = backup(V)
            V = Qs[t].max(axis=1)
        return QMDPValues(Qs, model.num_hidden, horizon, horizon, 0.0)
    res = np.inf
    for it in range(1, max_iterations + 1):
        Q = backup(V)
        V_new = Q.max(axis=1)
        res = float(np.max(np.abs(V_new - V)))
        V = V_new
        if res < epsilon:
            return QMDPValues(Q, model.num_hidden, None, it, res)
    raise RuntimeError(f"QMDP value iteration did not converge in {max_iterations} sweeps (residual {res:.3g})")


def _support(belief, X: int) -> tuple[np.ndarray, np.ndarray]:
    """``(hidden indices (K,), weights (K,))`` of a categorical belief over X states."""
    sup = getattr(belief, "support", None)
    if sup is not None:  # SparseCategoricalBelief: never densified
        if belief.num_states != X:
            raise ValueError(f"the belief is over {belief.num_states} hidden states; this model has {X}")
        return np.asarray(sup), np.asarray(belief.weights)
    probs = getattr(belief, "probs", None)
    if probs is None:
        raise TypeError(
            f"QMDP acts on a categorical belief (probs over the hidden states), got {type(belief).__name__}"
        )
    p = np.asarray(probs, dtype=float)
    if p.shape != (X,):
        raise ValueError(f"the belief has {p.shape} probabilities; this model has {X} hidden states")
    nz = np.flatnonzero(p)
    return nz, p[nz]


class QMDPPlanner:
    """The QMDP policy behind the Planner contract (``planner=qmdp``; budgetless).

    Args:
        model: a TabularPOMDP or a SparsePOMDP.
        horizon: see :func:`solve_qmdp`; with a horizon, a decision without ``steps_left`` counts the
            decisions taken since :meth:`reset`.
        epsilon, max_bytes: see :func:`solve_qmdp`.

    The MDP is solved once per (model, horizon, epsilon): the runner builds a planner per episode.
    """

    def __init__(self, model, horizon: int | None = None, epsilon: float = 1e-9, max_bytes: int = MAX_BYTES):
        self.model, self.horizon = model, horizon
        self.values = per_model(
            model, ("qmdp", horizon, epsilon), lambda: solve_qmdp(model, horizon, epsilon, max_bytes=max_bytes)
        )
        self.steps_taken = 0

    def reset(self) -> None:
        self.steps_taken = 0

    def advance(self, a, o) -> None:
        self.steps_taken += 1

    def q_values(self, s: int, belief, steps_to_go: int | None = None) -> np.ndarray:
        """``sum_x b(x) Q(s * X + x, a)``, shape (A,); NaN for the actions illegal in ``s``."""
        X, A = self.values.num_hidden, self.model.num_actions
        if not 0 <= s < self.model.num_states:
            raise ValueError(f"state {s!r} is outside 0..{self.model.num_states - 1}")
        sup, w = _support(belief, X)
        legal = np.asarray(self.model.actions(s), dtype=np.int64)
        q = np.full(A, np.nan)
        q[legal] = w @ self.values.at(steps_to_go)[s * X + sup][:, legal]
        return q

    def plan(self, s, belief, budget=None, steps_left: int | None = None) -> PlanResult:
        t0 = time.perf_counter()
        togo = steps_left
        if togo is None and self.horizon is not None:
            togo = max(1, self.horizon - self.steps_taken)
        q = self.q_values(s, belief, togo)
        a = int(np.nanargmax(q))  # the first legal action among ties
        A = self.model.num_actions
        return PlanResult(
            a, q, np.zeros(A, dtype=np.int64), 0, time.perf_counter() - t0, float(q[a]), {"horizon": self.horizon}
        )
