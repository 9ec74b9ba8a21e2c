"""Simplex HP²-MDPs from N component MDPs: ``T_θ = Σ_i θ_i T_i``, θ on the (N-1)-simplex (seed Ch.5).

This is the construction of the seed's Example 2 (dry / wet / frozen weather MDPs mixed by
θ = (θ_D, θ_W, θ_F)) and of §5.2 (a human operator who acts as a linear combination of N MDPs,
beside a known autonomous operator).  A transition that differs between components is the
degree-1 simplex Bernstein polynomial with the components' probabilities at the vertices; one
that all components share is a θ-free constant (a robot's own action, a deterministic move), so
observing it leaves the belief unchanged.

Shapes: ``N`` components, ``S`` states, ``A`` actions.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from hybridsa.beliefs.bernstein import BernsteinPoly
from hybridsa.models.hppmdp import HPPMDP
from hybridsa.types import ModelError


def mixture_hppmdp(
    Ts: Sequence[np.ndarray],
    R: np.ndarray,
    terminal=None,
    legal=None,
    outcome_rewards=None,
    discount: float = 1.0,
    tol: float = 1e-12,
) -> HPPMDP:
    """The simplex HP²-MDP ``T_θ(s, a, s') = Σ_i θ_i T_i(s, a, s')``.

    Args:
        Ts: N arrays (S, A, S), each a stochastic transition table (rows of legal, non-terminal
            (s, a) sum to 1).
        R: (S, A) reward of acting (a cost is negative).
        terminal: optional (S,) bool: absorbing states (no rows).
        legal: optional (S, A) bool: legal actions (default all).
        outcome_rewards: optional ``{(s, a, s2): r}``.

    Returns:
        an HPPMDP with ``domain='simplex'``, ``dim=N`` and a uniform (Dirichlet(1, ..., 1)) prior.

    Raises:
        ModelError: mismatched shapes, fewer than 2 components, or a row that is not a
            distribution in some component (named by component, s and a).
    """
    Ts = [np.asarray(T, dtype=float) for T in Ts]
    if len(Ts) < 2:
        raise ModelError(f"a simplex mixture needs at least 2 component MDPs, got {len(Ts)}")
    S, A, _ = Ts[0].shape
    for i, T in enumerate(Ts):
        if T.shape != (S, A, S):
            raise ModelError(f"component {i} has shape {T.shape}, expected {(S, A, S)}")
    R = np.asarray(R, dtype=float)
    if R.shape != (S, A):
        raise ModelError(f"R must have shape ({S}, {A}), got {R.shape}")
    term = np.zeros(S, bool) if terminal is None else np.asarray(terminal, bool)
    legal = np.ones((S, A), bool) if legal is None else np.asarray(legal, bool)
    N = len(Ts)
    rows, rewards = {}, {}
    for s in range(S):
        if term[s]:
            continue
        for a in range(A):
            if not legal[s, a]:
                continue
            P = np.stack([T[s, a] for T in Ts])  # (N, S)
            for i in range(N):
                if np.any(P[i] < -tol) or abs(P[i].sum() - 1.0) > 1e-9:
                    raise ModelError(f"component {i}: row (s={s}, a={a}) is not a distribution (sum {P[i].sum():.6g})")
            row = {}
            for s2 in np.flatnonzero(P.max(axis=0) > tol):
                col = P[:, s2]
                if np.ptp(col) <= tol:
                    row[int(s2)] = float(col[0])  # the same in every component: θ-free
                else:
                    row[int(s2)] = BernsteinPoly.linear(0.0, col, "simplex")
            rows[(s, a)] = row
            rewards[(s, a)] = float(R[s, a])
    return HPPMDP(S, A, rows, rewards, outcome_rewards=outcome_rewards, domain="simplex", dim=N, discount=discount)


def dirichlet_hidden(dim: int, alpha: float = 1.0):
    """``sample_hidden`` for a Problem: θ ~ Dirichlet(alpha, ..., alpha) (alpha = 1: the uniform prior)."""
    a = np.full(int(dim), float(alpha))

    def sample(rng: np.random.Generator):
        return rng.dirichlet(a).tolist()

    return sample
