"""Exact discrete belief over a finite hidden state (seed eq. 2.6), with hidden dynamics.

The belief is bound to a *hidden model* that gives, for an observed transition, the matrix
``L[x, x'] = P(s', x', o | s, x, a)``; the update is ``b'(x') ∝ Σ_x b(x) L[x, x']``.
:class:`hybridsa.models.pomdp.TabularPOMDP` is such a hidden model (Tiger, SO-SAS).
"""

from __future__ import annotations

import math
from typing import Any, Protocol

import numpy as np

from hybridsa.beliefs.mixture_table import MixtureTable, categorical_table
from hybridsa.types import ImpossibleObservation


class HiddenModel(Protocol):
    def likelihood(self, s: Any, a: int, s2: Any, o: Any = None) -> np.ndarray:
        """``L[x, x']`` of shape (X, X)."""


class CategoricalBelief:
    """An immutable probability vector over ``X`` hidden states.

    Args:
        probs: shape (X,), non-negative, summing to 1 (within 1e-9).
        model: the hidden model used by :meth:`update` (optional for a pure distribution).
        log_evidence: accumulated log-probability of everything conditioned on so far.
    """

    __slots__ = ("_cum", "log_evidence", "model", "probs")

    def __init__(self, probs, model: HiddenModel | None = None, log_evidence: float = 0.0):
        p = np.asarray(probs, dtype=float)
        if p.ndim != 1 or len(p) == 0:
            raise ValueError(f"probs must be a non-empty vector, got shape {p.shape}")
        if np.any(p < 0) or np.any(p > 1) or not np.all(np.isfinite(p)):
            raise ValueError(f"probs must lie in [0, 1], got {p}")
        if abs(p.sum() - 1.0) > 1e-9:
            raise ValueError(f"probs must sum to 1, got {p.sum()!r}")
        p = p / p.sum()
        p.setflags(write=False)
        self.probs, self.model, self.log_evidence = p, model, float(log_evidence)
        self._cum = None

    @classmethod
    def uniform(cls, n: int, model: HiddenModel | None = None) -> CategoricalBelief:
        return cls(np.full(n, 1.0 / n), model)

    @classmethod
    def point(cls, n: int, x: int, model: HiddenModel | None = None) -> CategoricalBelief:
        p = np.zeros(n)
        p[x] = 1.0
        return cls(p, model)

    def __len__(self) -> int:
        return len(self.probs)

    def update(self, s, a: int, s2, o=None) -> CategoricalBelief:
        """Bayes update on ``(s, a, s2, o)``; raises ImpossibleObservation if it has prob. 0."""
        if self.model is None:
            raise ValueError("this CategoricalBelief has no hidden model bound; cannot update")
        joint = self.probs @ self.model.likelihood(s, a, s2, o)
        z = float(joint.sum())
        if not z > 0.0:
            raise ImpossibleObservation(self, s, a, (s2, o) if o is not None else s2)
        return CategoricalBelief._trusted(joint / z, self.model, self.log_evidence + math.log(z))

    @classmethod
    def _trusted(cls, p: np.ndarray, model, log_evidence: float) -> CategoricalBelief:
        # Skips validation: p was produced by a normalised product of valid distributions.
        b = object.__new__(cls)
        p.setflags(write=False)
        b.probs, b.model, b.log_evidence, b._cum = p, model, log_evidence, None
        return b

    def sample(self, rng: np.random.Generator, n: int | None = None):
        """One hidden index (int) or a list of ``n`` of them."""
        if self._cum is None:
            cum = np.cumsum(self.probs)
            cum[-1] = 1.0
            self._cum = cum
        if n is None:
            return int(np.searchsorted(self._cum, rng.random(), side="right"))
        return np.searchsorted(self._cum, rng.random(n), side="right").tolist()

    def lower_root(self) -> MixtureTable:
        """The belief as a table the compiled search draws each simulation's hidden index from (mixture_table.py)."""
        return categorical_table(self.probs)

    def mean(self) -> np.ndarray:
        """The probability vector itself (the mean of the one-hot encoding), shape (X,)."""
        return self.probs

    def var(self) -> np.ndarray:
        """Per-category Bernoulli variance p(1-p), shape (X,)."""
        return self.probs * (1.0 - self.probs)

    def features(self, spec=None) -> np.ndarray:
        """The probabilities, shape (X,)."""
        return np.array(self.probs, dtype=np.float32)

    def key(self, decimals: int = 12) -> tuple:
        """A canonical hashable key (rounded probabilities) for memoising exact solvers."""
        return tuple(np.round(self.probs, decimals).tolist())

    def __repr__(self) -> str:
        return f"CategoricalBelief({np.array2string(self.probs, precision=4)})"
