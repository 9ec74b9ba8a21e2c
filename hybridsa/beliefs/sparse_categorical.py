"""An exact discrete belief kept as (support, weights): updates cost O(support x row size).

For a POMDP with 10^4-10^5 hidden states the belief usually covers a small part of the space
(RockSample(7, 8) flattened: 12,545 states, but the robot's cell is known, so at most 256 have
mass).  The dense :class:`~hybridsa.beliefs.CategoricalBelief` pays O(X + nnz(T_a)) per update;
this one gathers only the CSR rows of its support:

    b'(x') ∝ O(o | a, x') * sum_{x in support} b(x) T(x' | x, a).

It is bound to a model that exposes the CSR layout of
:class:`~hybridsa.models.sparse_pomdp.SparsePOMDP`: ``T`` with rows ``x * A + a``,
``observation_column(a, o)`` of shape (X,), ``num_actions``, ``num_observations`` and ``num_hidden``.
"""

from __future__ import annotations

import math

import numpy as np

from hybridsa.beliefs.mixture_table import MixtureTable, categorical_table
from hybridsa.types import ImpossibleObservation, check_indices


class SparseCategoricalBelief:
    """An immutable distribution over ``X`` hidden states, stored on its support.

    Args:
        support: shape (K,), sorted distinct state indices with positive mass.
        weights: shape (K,), positive, summing to 1 (within 1e-9).
        num_states: X.
        model: the bound sparse model (optional for a pure distribution).
        log_evidence: accumulated log-probability of what was conditioned on.
    """

    __slots__ = ("_cum", "log_evidence", "model", "num_states", "support", "weights")

    def __init__(self, support, weights, num_states: int, model=None, log_evidence: float = 0.0):
        sup = np.asarray(support, dtype=np.int64)
        w = np.asarray(weights, dtype=float)
        if sup.ndim != 1 or sup.shape != w.shape or len(sup) == 0:
            raise ValueError(f"support and weights must be equal-length non-empty vectors, got {sup.shape}, {w.shape}")
        if np.any(sup < 0) or np.any(sup >= num_states) or np.any(np.diff(sup) <= 0):
            raise ValueError(f"support must be sorted distinct indices in 0..{num_states - 1}")
        if not np.all(np.isfinite(w)) or np.any(w <= 0) or np.any(w > 1):
            raise ValueError("weights must lie in (0, 1]")
        if abs(w.sum() - 1.0) > 1e-9:
            raise ValueError(f"weights must sum to 1, got {w.sum()!r}")
        self._set(sup, w / w.sum(), int(num_states), model, float(log_evidence))

    def _set(self, sup, w, X, model, ev):
        sup.setflags(write=False)
        w.setflags(write=False)
        self.support, self.weights, self.num_states = sup, w, X
        self.model, self.log_evidence, self._cum = model, ev, None

    @classmethod
    def from_probs(cls, probs, model=None) -> SparseCategoricalBelief:
        """From a dense probability vector of shape (X,)."""
        p = np.asarray(probs, dtype=float)
        sup = np.flatnonzero(p > 0)
        return cls(sup, p[sup], len(p), model)

    @classmethod
    def uniform(cls, n: int, model=None) -> SparseCategoricalBelief:
        return cls(np.arange(n), np.full(n, 1.0 / n), n, model)

    def __len__(self) -> int:
        return self.num_states

    @property
    def probs(self) -> np.ndarray:
        """The dense probability vector, shape (X,)."""
        p = np.zeros(self.num_states)
        p[self.support] = self.weights
        return p

    def update(self, s, a: int, s2, o=None) -> SparseCategoricalBelief:
        """Bayes update on action ``a`` and observation ``o``; raises ImpossibleObservation at prob. 0.

        Raises:
            IndexRangeError: ``a`` or ``o`` out of range (``support * A + a`` would read other
                states' rows, and a negative ``o`` would wrap).
        """
        m = self.model
        if m is None:
            raise ValueError("this SparseCategoricalBelief has no model bound; cannot update")
        if o is None:
            raise ValueError("a POMDP belief update needs the observation o")
        T, A = m.T, m.num_actions
        check_indices("SparseCategoricalBelief.update", (a, A, "action a"), (o, m.num_observations, "observation o"))
        rows = self.support * A + a
        starts, ends = T.indptr[rows], T.indptr[rows + 1]
        cnt = ends - starts
        total = int(cnt.sum())
        # positions of every entry of the gathered rows, without a Python loop
        pos = np.repeat(starts - np.concatenate(([0], np.cumsum(cnt)[:-1])), cnt) + np.arange(total)
        x2 = T.indices[pos]
        v = T.data[pos] * np.repeat(self.weights, cnt) * m.observation_column(a, o)[x2]
        keep = v > 0
        x2, v = x2[keep], v[keep]
        if len(v) == 0:
            raise ImpossibleObservation(self, s, a, (s2, o))
        sup, inv = np.unique(x2, return_inverse=True)
        w = np.bincount(inv, weights=v)
        z = float(w.sum())
        b = object.__new__(SparseCategoricalBelief)
        b._set(sup.astype(np.int64), w / z, self.num_states, m, self.log_evidence + math.log(z))
        return b

    def sample(self, rng: np.random.Generator, n: int | None = None):
        """One hidden index (int) or a list of ``n`` of them."""
        if self._cum is None:
            cum = np.cumsum(self.weights)
            cum[-1] = 1.0
            self._cum = cum
        if n is None:
            return int(self.support[np.searchsorted(self._cum, rng.random(), side="right")])
        return self.support[np.searchsorted(self._cum, rng.random(n), side="right")].tolist()

    def lower_root(self) -> MixtureTable:
        """The belief as a table the compiled search draws each simulation's hidden index from (mixture_table.py)."""
        return categorical_table(self.weights, self.support)

    def mean(self) -> np.ndarray:
        """The dense probability vector (mean of the one-hot encoding), shape (X,)."""
        return self.probs

    def var(self) -> np.ndarray:
        """Per-state Bernoulli variance p(1 - p), shape (X,)."""
        p = self.probs
        return p * (1.0 - p)

    def features(self, spec=None) -> np.ndarray:
        """The dense probabilities as float32, shape (X,)."""
        return self.probs.astype(np.float32)

    def key(self, decimals: int = 12) -> tuple:
        """A hashable key (support and rounded weights) for memoising node beliefs."""
        return (self.support.tobytes(), np.round(self.weights, decimals).tobytes())

    def __repr__(self) -> str:
        return f"SparseCategoricalBelief(support={len(self.support)} of {self.num_states})"
