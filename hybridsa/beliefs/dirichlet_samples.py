"""The model-side draws of the Dirichlet beliefs: what a generative model steps with.

* :class:`TransitionSample`: one draw of every unknown transition row of a
  :class:`~hybridsa.beliefs.dirichlet.DirichletCounts` belief.
* :class:`BAMOMDPSample`: one root sample ``(θ̃, φ)`` of a
  :class:`~hybridsa.beliefs.dirichlet.BAMOMDPBelief` (the BA-MOMDP's hidden state in simulation).
"""

from __future__ import annotations

import random

import numpy as np


def dirichlet_rows(rng: np.random.Generator, alpha: np.ndarray, n: int | None) -> np.ndarray:
    """Draw Dirichlet rows: ``alpha`` (..., W) -> shape (..., W), or (n, ..., W) when ``n`` is given."""
    # Gamma(0) draws are exactly 0, so zero-padded / structurally impossible entries stay 0.
    # standard_gamma returns exactly gamma(shape, scale=1)'s draws (numpy multiplies by the scale
    # 1.0) and skips broadcasting a second parameter: 1.5x faster on the BA-MOMDP's root samples.
    g = rng.standard_gamma(alpha if n is None else np.broadcast_to(alpha, (n, *alpha.shape)))
    return g / g.sum(axis=-1, keepdims=True)


class TransitionSample:
    """One draw of every unknown transition row, in a form a generative model can step with.

    Attributes:
        probs: shape (R, W) row probabilities, zero-padded past each row's support.
        supports: R tuples, the successor states of each row (shared with the belief).
        rows: maps a row key to its row index (shared with the belief).
        row_key: ``(s, a) -> key`` (shared with the belief).
    """

    __slots__ = ("_cum", "probs", "row_key", "rows", "supports")

    def __init__(self, probs: np.ndarray, supports, rows, row_key):
        self.probs, self.supports, self.rows, self.row_key = probs, supports, rows, row_key
        self._cum = None

    def distribution(self, s, a) -> dict:
        """``{s2: P(s2 | s, a)}`` for the sampled row of ``(s, a)``."""
        r = self.rows[self.row_key(s, a)]
        return dict(zip(self.supports[r], self.probs[r, : len(self.supports[r])].tolist()))

    def step(self, s, a, rng: random.Random):
        """Draw ``s2`` from the sampled row of ``(s, a)`` with a scalar stream (fast path)."""
        if self._cum is None:
            self._cum = np.cumsum(self.probs, axis=1).tolist()
        r = self.rows[self.row_key(s, a)]
        cum, u = self._cum[r], rng.random() * self._cum[r][-1]
        for i, c in enumerate(cum):
            if u < c:
                return self.supports[r][i]
        return self.supports[r][len(self.supports[r]) - 1]

    def __eq__(self, other) -> bool:
        return isinstance(other, TransitionSample) and np.array_equal(self.probs, other.probs)

    __hash__ = None

    def __repr__(self) -> str:
        return f"TransitionSample(rows={len(self.supports)})"


class BAMOMDPSample:
    """One root sample of the BA-MOMDP: a hidden level θ̃ and hidden dynamics φ.

    Unpacks as ``theta_index, phi = sample``.

    Attributes:
        theta_index: int, the index of θ̃ in the belief's ``thetas``.
        theta: the θ̃ value itself (a float or an array).
        phi: shape (G, K, K), ``phi[g, i, j] = P(θ̃' = j | θ̃ = i)`` under action group g.
        hidden_key: ``a -> g | None`` (None: the action leaves θ̃ unchanged).
    """

    __slots__ = ("hidden_key", "phi", "theta", "theta_index")

    def __init__(self, theta_index: int, theta, phi: np.ndarray, hidden_key):
        self.theta_index, self.theta, self.phi, self.hidden_key = theta_index, theta, phi, hidden_key

    def __iter__(self):
        yield self.theta_index
        yield self.phi

    def advance(self, a: int, rng: random.Random, thetas=None) -> BAMOMDPSample:
        """The hidden state after action ``a``: θ̃' ~ phi[g, θ̃] (φ is fixed, as in root sampling).

        Args:
            a: the action taken.
            rng: the scalar stream of ``Model.step``.
            thetas: the belief's θ̃ values, to fill ``theta`` of the result (else None).
        """
        g = self.hidden_key(a)
        if g is None:
            return self
        row, u, j = self.phi[g, self.theta_index], rng.random(), 0
        cum = row[0]
        while u >= cum and j < len(row) - 1:
            j += 1
            cum += row[j]
        return BAMOMDPSample(j, None if thetas is None else thetas[j], self.phi, self.hidden_key)

    def __eq__(self, other) -> bool:
        return (
            isinstance(other, BAMOMDPSample)
            and self.theta_index == other.theta_index
            and np.array_equal(self.phi, other.phi)
        )

    __hash__ = None

    def __repr__(self) -> str:
        return f"BAMOMDPSample(theta_index={self.theta_index}, theta={self.theta!r})"
