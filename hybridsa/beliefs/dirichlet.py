"""Dirichlet beliefs over unknown categorical transitions: BAMDP-L and the BA-MOMDP.

* :class:`DirichletCounts` (BAMDP-L, seed Ch.5): one independent Dirichlet per transition row
  ``(s, a)`` over its declared successors.  Its samples are :class:`TransitionSample` tables.
* :class:`BAMOMDPBelief` (seed Ch.6, Def. 7, eq. 11, Algorithm 1): a joint belief over a
  discrete hidden θ̃ and Dirichlet counts φ over θ̃'s unknown dynamics, as a weighted set of
  ``(θ̃, φ)`` hypotheses kept to the K most probable (approximate belief monitoring).

Counts here include the prior pseudo-counts α₀ (uniform 1s by default), so every predictive
probability is ``α_i / Σ α``.  The seed writes ``φ / Σ φ`` with φ starting at zero (Ch.6
Algorithm 1) and ``(φ + 1) / (Σ φ + 1)`` (Ch.6 eq. 2); both are the uniform-prior Dirichlet
predictive ``(φ + 1) / (Σ φ + n)`` once the 0/0 at the start and the typo in the
denominator are fixed.

What one draw of these beliefs looks like to a model (a sampled transition table, a sampled
(θ̃, φ)) is in :mod:`hybridsa.beliefs.dirichlet_samples`.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Hashable, Mapping, Sequence

import numpy as np

from hybridsa.beliefs.dirichlet_samples import BAMOMDPSample, TransitionSample, dirichlet_rows
from hybridsa.types import ImpossibleObservation, ModelError


def _default_row_key(s, a):
    return (s, a)


class DirichletCounts:
    """BAMDP-L belief: an independent Dirichlet over each unknown transition row.

    Args:
        support: ``{row_key: successors}``; a row's Dirichlet lives on its declared successors.
        prior: pseudo-counts, a scalar for every entry (default 1: uniform) or
            ``{row_key: sequence}`` matching each row's successors (missing rows get 1s);
            all entries must be > 0.
        row_key: ``(s, a) -> key`` naming the row that ``(s, a)`` uses (default ``(s, a)``);
            rows can be tied by mapping several pairs to one key.

    ``mean()``/``var()`` are the posterior moments of all probabilities, concatenated row by
    row in ``support`` order, shape (sum of support sizes,).
    """

    __slots__ = ("_alpha", "_cols", "log_evidence", "row_key", "rows", "supports")

    def __init__(
        self,
        support: Mapping[Hashable, Sequence],
        prior: float | Mapping = 1.0,
        row_key: Callable[[Hashable, int], Hashable] | None = None,
    ):
        if not support:
            raise ModelError("DirichletCounts needs at least one row in support")
        self.row_key = row_key or _default_row_key
        self.rows = {k: i for i, k in enumerate(support)}
        self.supports = tuple(tuple(v) for v in support.values())
        self._cols = tuple({s2: j for j, s2 in enumerate(sup)} for sup in self.supports)
        width = max(len(sup) for sup in self.supports)
        alpha = np.zeros((len(self.supports), width))
        for key, r in self.rows.items():
            n = len(self.supports[r])
            if n == 0 or len(self._cols[r]) != n:
                raise ModelError(f"row {key!r} needs distinct successors, got {self.supports[r]!r}")
            pr = prior.get(key, 1.0) if isinstance(prior, Mapping) else prior
            pr = np.broadcast_to(np.asarray(pr, dtype=float), (n,))
            if not np.all(pr > 0) or not np.all(np.isfinite(pr)):
                raise ModelError(f"prior pseudo-counts of row {key!r} must be finite and > 0, got {pr}")
            alpha[r, :n] = pr
        alpha.setflags(write=False)
        self._alpha, self.log_evidence = alpha, 0.0

    def _row(self, s, a) -> int:
        key = self.row_key(s, a)
        try:
            return self.rows[key]
        except KeyError:
            raise ModelError(
                f"no Dirichlet row {key!r} for state {s!r}, action {a!r}; declared rows: {list(self.rows)[:5]}..."
            ) from None

    def update(self, s, a: int, s2, o=None) -> DirichletCounts:
        """Add one count to ``alpha[(s, a)][s2]``; ``o`` is unused (s2 is the observation)."""
        r = self._row(s, a)
        c = self._cols[r].get(s2)
        if c is None:
            raise ImpossibleObservation(
                self,
                s,
                a,
                s2,
                f"{s2!r} is not in the declared support {self.supports[r]!r} of row {self.row_key(s, a)!r}",
            )
        alpha = self._alpha.copy()
        p = alpha[r, c] / alpha[r].sum()
        alpha[r, c] += 1.0
        alpha.setflags(write=False)
        new = object.__new__(DirichletCounts)
        new.row_key, new.rows, new.supports, new._cols = self.row_key, self.rows, self.supports, self._cols
        new._alpha, new.log_evidence = alpha, self.log_evidence + math.log(p)
        return new

    @property
    def alpha(self) -> np.ndarray:
        """Posterior Dirichlet parameters (prior + counts), shape (R, W), zero-padded, read-only."""
        return self._alpha

    def counts(self, s, a) -> dict:
        """``{s2: alpha}`` (prior pseudo-counts plus observations) for the row of ``(s, a)``."""
        r = self._row(s, a)
        return dict(zip(self.supports[r], self._alpha[r].tolist()))

    def predictive(self, s, a) -> dict:
        """The posterior-predictive ``{s2: E[P(s2 | s, a)]} = alpha / sum(alpha)``."""
        r = self._row(s, a)
        return dict(zip(self.supports[r], (self._alpha[r] / self._alpha[r].sum()).tolist()))

    def _flat(self, x: np.ndarray) -> np.ndarray:
        return x[self._alpha > 0]  # row-major: row by row, in support order

    def mean(self) -> np.ndarray:
        """Posterior means of all row probabilities, shape (sum of support sizes,)."""
        return self._flat(self._alpha / self._alpha.sum(axis=1, keepdims=True))

    def var(self) -> np.ndarray:
        """Dirichlet variances α_i (α₀ - α_i) / (α₀² (α₀ + 1)), same shape as mean()."""
        a0 = self._alpha.sum(axis=1, keepdims=True)
        return self._flat(self._alpha * (a0 - self._alpha) / (a0**2 * (a0 + 1.0)))

    def sample(self, rng: np.random.Generator, n: int | None = None):
        """One :class:`TransitionSample` (all rows drawn), or a list of ``n`` of them."""
        probs = dirichlet_rows(rng, self._alpha, n)
        if n is None:
            return TransitionSample(probs, self.supports, self.rows, self.row_key)
        return [TransitionSample(p, self.supports, self.rows, self.row_key) for p in probs]

    def features(self, spec=None) -> np.ndarray:
        """``[mean() (sum of support sizes), log1p(alpha total per row) (R)]`` as float32."""
        return np.concatenate([self.mean(), np.log1p(self._alpha.sum(axis=1))]).astype(np.float32)

    def __repr__(self) -> str:
        return f"DirichletCounts(rows={len(self.supports)}, log_evidence={self.log_evidence:.3f})"


def _always_key_zero(a: int) -> int:
    return 0


class BAMOMDPBelief:
    """Joint belief over a discrete hidden θ̃ and Dirichlet counts φ of its unknown dynamics.

    Follows seed Ch.6 Algorithm 1: for each hypothesis ``(θ̃, φ)`` and successor θ̃',
    ``b'(θ̃', φ + δ) += b(θ̃, φ) · P(s' | s, a, θ̃) · α_{θ̃θ̃'} / Σ α_{θ̃·}`` with α the prior plus
    φ; equal ``(θ̃', φ')`` are merged, then only the ``top_k`` most probable are kept and
    renormalised (the dropped mass is reported in ``dropped_mass``).

    Args:
        obs_likelihood: ``f(s, a, s2, theta_index) -> P(s2 | s, a, θ̃)`` (float); with
            ``vectorised=True`` it receives ``np.arange(K)`` and returns shape (K,).
        thetas: the K hidden levels θ̃, shape (K,) or (K, d) (e.g. ``[0, 1/3, 2/3, 1]``).
        b0: shape (K,), the initial belief over θ̃ (default uniform).
        num_keys: G, the number of action groups with their own unknown dynamics.
        hidden_key: ``a -> g in [0, G) | None``; None means action ``a`` leaves θ̃ fixed (e.g.
            an autonomy action).  Default: every action uses group 0.
        prior: Dirichlet pseudo-counts, a scalar (default 1: uniform) or shape (G, K, K); a 0
            marks a structurally impossible transition (e.g. tiredness never decreases).
        top_k: hypotheses kept after each update (None: exact, unbounded).
        vectorised: see ``obs_likelihood``.

    ``log_evidence`` accumulates ``log Σ_h b(h) P(s' | s, a, θ̃_h)`` under the truncated belief.
    """

    __slots__ = (
        "_counts",
        "_cum",
        "_idx",
        "_w",
        "dropped_mass",
        "hidden_key",
        "log_evidence",
        "obs_likelihood",
        "prior",
        "thetas",
        "top_k",
        "total_dropped_mass",
        "vectorised",
    )

    def __init__(
        self,
        obs_likelihood: Callable,
        thetas,
        b0=None,
        *,
        num_keys: int = 1,
        hidden_key: Callable[[int], int | None] | None = None,
        prior=1.0,
        top_k: int | None = None,
        vectorised: bool = False,
    ):
        th = np.asarray(thetas, dtype=float)
        k = th.shape[0]
        p0 = np.full(k, 1.0 / k) if b0 is None else np.asarray(b0, dtype=float)
        if p0.shape != (k,) or np.any(p0 < 0) or abs(p0.sum() - 1.0) > 1e-9:
            raise ValueError(f"b0 must be a probability vector of shape ({k},), got {p0}")
        pr = np.array(np.broadcast_to(np.asarray(prior, dtype=float), (num_keys, k, k)))
        if np.any(pr < 0) or not np.all(np.isfinite(pr)) or np.any(pr.sum(axis=2) <= 0):
            raise ModelError(
                "prior pseudo-counts must be finite, >= 0, with a positive entry in "
                f"every (group, θ̃) row; got row sums {pr.sum(axis=2).tolist()}"
            )
        if top_k is not None and top_k < 1:
            raise ValueError(f"top_k must be >= 1 or None, got {top_k}")
        th.setflags(write=False)
        pr.setflags(write=False)
        self.thetas, self.obs_likelihood, self.vectorised = th, obs_likelihood, vectorised
        self.hidden_key, self.prior, self.top_k = hidden_key or _always_key_zero, pr, top_k
        nz = np.flatnonzero(p0 > 0)
        self._set(nz, np.zeros((len(nz), num_keys, k, k), dtype=np.int64), p0[nz] / p0[nz].sum())
        self.log_evidence, self.dropped_mass, self.total_dropped_mass = 0.0, 0.0, 0.0

    def _set(self, idx, counts, w) -> None:
        for x in (idx, counts, w):
            x.setflags(write=False)
        self._idx, self._counts, self._w, self._cum = idx, counts, w, None

    def _lik(self, s, a, s2) -> np.ndarray:
        k = len(self.thetas)
        if self.vectorised:
            lik = np.asarray(self.obs_likelihood(s, a, s2, np.arange(k)), dtype=float)
        else:
            lik = np.array([self.obs_likelihood(s, a, s2, i) for i in range(k)], dtype=float)
        if lik.shape != (k,) or np.any(lik < 0) or np.any(lik > 1 + 1e-12) or not np.all(np.isfinite(lik)):
            raise ModelError(
                f"obs_likelihood for s={s!r}, a={a!r}, s2={s2!r} gave {lik}; expected {k} probabilities in [0, 1]"
            )
        return lik

    def update(self, s, a: int, s2, o=None) -> BAMOMDPBelief:
        """One step of Algorithm 1 plus merge and top-K truncation; ``o`` is unused."""
        w = self._w * self._lik(s, a, s2)[self._idx]
        z = float(w.sum())
        if not z > 0:
            raise ImpossibleObservation(self, s, a, s2, "no hypothesis θ̃ gives it probability > 0")
        live = w > 0
        idx, counts, w = self._idx[live], self._counts[live], w[live] / z
        g = self.hidden_key(a)
        if g is not None:
            if not 0 <= g < self.prior.shape[0]:
                raise ModelError(f"hidden_key({a!r}) = {g!r}, expected None or 0..{self.prior.shape[0] - 1}")
            alpha = self.prior[g, idx] + counts[np.arange(len(idx)), g, idx]  # (H, K)
            p = alpha / alpha.sum(axis=1, keepdims=True)
            hh, nxt = np.nonzero(p > 0)
            moved = counts[hh].copy()
            moved[np.arange(len(hh)), g, idx[hh], nxt] += 1
            # Different paths with the same transition multiset and end point are one hypothesis.
            rows = np.column_stack([nxt, moved.reshape(len(hh), -1)])
            uniq, inv = np.unique(rows, axis=0, return_inverse=True)
            w = np.bincount(inv.ravel(), weights=w[hh] * p[hh, nxt], minlength=len(uniq))
            idx, counts = uniq[:, 0].copy(), uniq[:, 1:].reshape((len(uniq), *counts.shape[1:]))
        dropped = 0.0
        if self.top_k is not None and len(w) > self.top_k:
            order = np.argsort(-w, kind="stable")
            dropped = float(w[order[self.top_k :]].sum())
            keep = order[: self.top_k]
            idx, counts, w = idx[keep], counts[keep], w[keep] / w[keep].sum()
        new = object.__new__(BAMOMDPBelief)
        for name in ("thetas", "obs_likelihood", "vectorised", "hidden_key", "prior", "top_k"):
            setattr(new, name, getattr(self, name))
        new._set(np.ascontiguousarray(idx), np.ascontiguousarray(counts), w)
        new.log_evidence = self.log_evidence + math.log(z)
        new.dropped_mass, new.total_dropped_mass = dropped, self.total_dropped_mass + dropped
        return new

    # -- statistics -------------------------------------------------------------------------

    @property
    def num_hypotheses(self) -> int:
        return len(self._w)

    @property
    def hypotheses(self) -> list[tuple[int, np.ndarray, float]]:
        """``[(theta_index, counts (G, K, K) observed transitions, weight), ...]``."""
        return [(int(i), c, float(w)) for i, c, w in zip(self._idx, self._counts, self._w)]

    def marginal(self) -> np.ndarray:
        """P(θ̃ = k), shape (K,)."""
        return np.bincount(self._idx, weights=self._w, minlength=len(self.thetas))

    def expected_theta(self) -> np.ndarray:
        """E[θ̃] over the level values, shape () or (d,)."""
        return self.marginal() @ self.thetas

    def _alpha(self) -> np.ndarray:
        return self.prior[None] + self._counts  # (H, G, K, K)

    def expected_phi(self) -> np.ndarray:
        """E[φ], shape (G, K, K)."""
        a = self._alpha()
        return np.einsum("h,hgij->gij", self._w, a / a.sum(axis=3, keepdims=True))

    def mean(self, include_phi: bool = False) -> np.ndarray:
        """The marginal over θ̃ (K,) (the mean of its one-hot code); with E[φ] flattened appended."""
        m = self.marginal()
        return np.concatenate([m, self.expected_phi().ravel()]) if include_phi else m

    def var(self, include_phi: bool = False) -> np.ndarray:
        """p(1-p) of the marginal, shape (K,); with Var[φ] (law of total variance) appended."""
        m = self.marginal()
        v = m * (1.0 - m)
        if not include_phi:
            return v
        a = self._alpha()
        a0 = a.sum(axis=3, keepdims=True)
        mh = a / a0
        second = np.einsum("h,hgij->gij", self._w, mh * (1 - mh) / (a0 + 1.0) + mh**2)
        return np.concatenate([v, np.maximum(second - self.expected_phi() ** 2, 0.0).ravel()])

    def sample_arrays(self, rng: np.random.Generator, n: int) -> tuple[np.ndarray, np.ndarray]:
        """``n`` draws ``(θ̃, φ)`` as arrays: level indices (n,) int64 and φ (n, G, K, K) float64.

        A hypothesis by weight, then every Dirichlet row of its ``prior + counts`` in one gamma
        call: exactly the draws of :meth:`sample` (which wraps these), without an object per draw
        (what the compiled search's root sampling takes, via ``LoweredModel.sample_root``).
        """
        if self._cum is None:
            cum = np.cumsum(self._w)
            cum[-1] = 1.0
            self._cum = cum
        hs = np.searchsorted(self._cum, rng.random(n), side="right")
        return self._idx[hs], dirichlet_rows(rng, self._alpha()[hs], None)

    def sample(self, rng: np.random.Generator, n: int | None = None):
        """One :class:`BAMOMDPSample` ``(θ̃, φ ~ Dir(prior + counts))``, or a list of ``n``."""
        idx, phis = self.sample_arrays(rng, 1 if n is None else n)
        out = [BAMOMDPSample(int(i), self.thetas[i], phi, self.hidden_key) for i, phi in zip(idx, phis)]
        return out[0] if n is None else out

    def features(self, spec=None) -> np.ndarray:
        """``[marginal (K), E[φ] (G·K·K), log1p(E[observed counts] per row) (G·K)]``, float32."""
        counts = np.einsum("h,hgij->gi", self._w, self._counts.astype(float))
        return np.concatenate([self.marginal(), self.expected_phi().ravel(), np.log1p(counts).ravel()]).astype(
            np.float32
        )

    def __repr__(self) -> str:
        return (
            f"BAMOMDPBelief(K={len(self.thetas)}, hypotheses={self.num_hypotheses}, "
            f"marginal={np.array2string(self.marginal(), precision=3)})"
        )
