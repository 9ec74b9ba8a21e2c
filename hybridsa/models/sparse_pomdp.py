"""A standard POMDP stored sparsely: CSR transition and observation tables, never (S, X, A, S, X).

The dense :class:`~hybridsa.models.pomdp.TabularPOMDP` holds ``S X A S X`` floats; RockSample(7, 8)
as a flat POMDP (12,545 hidden states, 13 actions) would need ~16 GB.  Its rows have one or two
non-zero entries, so CSR holds it in a few MB.

Layout (hidden states x, actions a, observations o; one observable state s = 0, as the reader of
Cassandra files produces):

* ``T``: CSR of shape (X * A, X), row ``x * A + a``: P(x' | x, a);
* ``O``: CSR of shape (A * X, Z), row ``a * X + x'``: P(o | a, x');
* ``R``: dense (X, A) expected reward.

``step`` samples ``(x', o)`` jointly from a per-(x, a) outcome list, built from the CSR rows the
first time that row is used: loading costs nothing per row, and a warm row steps exactly as fast
as TabularPOMDP's (one random draw and one bisect).  ``likelihood`` returns sparse (X, X) matrices,
so :class:`~hybridsa.beliefs.CategoricalBelief` works unchanged, and
:class:`~hybridsa.beliefs.sparse_categorical.SparseCategoricalBelief` updates in time proportional
to the belief's support.
"""

from __future__ import annotations

from bisect import bisect_right
from itertools import accumulate

import numpy as np
import scipy.sparse as sp

from hybridsa.models.mdp import ROW_TOL, legal_table
from hybridsa.types import FastRNG, ModelError, check_indices


def _csr(M, shape: tuple[int, int], what: str) -> sp.csr_matrix:
    M = sp.csr_matrix(M, dtype=float, copy=True)  # a copy: validation renormalises in place
    if M.shape != shape:
        raise ModelError(f"{what} must have shape {shape}, got {M.shape}")
    M.sum_duplicates()
    M.eliminate_zeros()
    M.sort_indices()
    return M


class SparsePOMDP:
    """A finite POMDP with one observable state and sparse tables (see the module docstring).

    Args:
        T: sparse or dense (X * A, X), row ``x * A + a``: P(x' | x, a).
        R: (X, A) expected immediate reward.
        O: sparse or dense (A * X, Z), row ``a * X + x'``: P(o | a, x').
        discount: gamma in [0, 1].
        terminal_hidden: optional boolean mask (X,): entering such a state ends the episode
            (``done``).  Cassandra files have no terminal states; generators that flatten an
            episodic domain (RockSample's exit) mark them here.
        names: optional labels: "hidden", "actions", "observations".
        tolerance: the largest accepted |row sum - 1| (rows are renormalised exactly).

    Raises:
        ModelError: naming the (state, action) or (action, end state) row that is malformed.
    """

    num_states = 1

    def __init__(self, T, R, O, discount: float = 1.0, terminal_hidden=None, names=None, tolerance: float = ROW_TOL):
        R = np.asarray(R, dtype=float)
        if R.ndim != 2:
            raise ModelError(f"R must have shape (X, A), got {R.shape}")
        X, A = R.shape
        if not np.all(np.isfinite(R)):
            raise ModelError("R has non-finite entries")
        if not 0.0 <= discount <= 1.0:
            raise ModelError(f"discount must lie in [0, 1], got {discount}")
        self.names = dict(names or {})
        T = _csr(T, (X * A, X), "T")
        O = sp.csr_matrix(O, dtype=float)
        if O.ndim != 2 or O.shape[0] != A * X:
            raise ModelError(f"O must have shape (A * X, Z) = ({A * X}, Z), got {O.shape}")
        O = _csr(O, O.shape, "O")
        self._check_rows(T, X * A, lambda r: self._label_xa(*divmod(r, A)), "T", tolerance)
        self._check_rows(O, A * X, lambda r: self._label_ax(*divmod(r, X)), "O", tolerance)
        self.T, self.O, self.R, self.discount = T, O, R, float(discount)
        self.num_hidden, self.num_actions, self.num_observations = X, A, O.shape[1]
        th = np.zeros(X, dtype=bool) if terminal_hidden is None else np.asarray(terminal_hidden, dtype=bool)
        if th.shape != (X,):
            raise ModelError(f"terminal_hidden must have shape ({X},), got {th.shape}")
        self.terminal_hidden = th
        self.terminal = np.zeros(1, dtype=bool)
        self.legal = np.ones((1, A), dtype=bool)
        self._actions = (tuple(range(A)),)
        self._Tp, self._Ti, self._Td = T.indptr.tolist(), T.indices, T.data
        self._Op, self._Oi, self._Od = O.indptr.tolist(), O.indices, O.data
        self._Rl, self._terml = R.tolist(), th.tolist()
        self._rows: dict = {}
        self._blocks: dict = {}
        self._lik_cache: dict = {}
        self._ocol: dict = {}
        self._flat = None

    # ----- validation -----
    def _label_xa(self, x: int, a: int) -> str:
        hn, an = self.names.get("hidden"), self.names.get("actions")
        return f"(state {hn[x] if hn else x}, action {an[a] if an else a})"

    def _label_ax(self, a: int, x2: int) -> str:
        hn, an = self.names.get("hidden"), self.names.get("actions")
        return f"(action {an[a] if an else a}, end state {hn[x2] if hn else x2})"

    @staticmethod
    def _check_rows(M: sp.csr_matrix, n: int, label, what: str, tol: float) -> None:
        d = M.data
        bad = np.flatnonzero(~np.isfinite(d) | (d < 0) | (d > 1))
        if len(bad):
            r = int(np.searchsorted(M.indptr, bad[0], side="right") - 1)
            raise ModelError(
                f"{what} row {label(r)}: entry {float(d[bad[0]])!r} for outcome "
                f"{int(M.indices[bad[0]])} is not a probability in [0, 1]"
            )
        sums = np.asarray(M.sum(axis=1)).ravel()
        bad = np.flatnonzero(np.abs(sums - 1.0) > tol)
        if len(bad):
            r = int(bad[0])
            raise ModelError(
                f"{what} row {label(r)} sums to {float(sums[r])!r}, not 1 (off by "
                f"{sums[r] - 1:+.3g}; tolerance {tol:g}; {len(bad)} bad row(s))"
            )
        # Renormalise rows off by more than rounding noise (the samplers pin each row's last
        # cumulative to 1 anyway); untouched rows keep their exact values for a bitwise round trip.
        scale = np.where(np.abs(sums - 1.0) > 1e-12, sums, 1.0)
        M.data /= np.repeat(scale, np.diff(M.indptr))

    # ----- generative model (hot path) -----
    def actions(self, s: int) -> tuple[int, ...]:
        """All actions (a Cassandra POMDP has no action masks)."""
        return self._actions[0]

    def _new_row(self, s, x, a):
        """Check ``(s, x, a)`` and cache its outcome row: step's only path to a row it has not seen.

        Rows are cached by the tuple (s, x, a), so this check, on a miss, covers every step at
        no cost to the hot path (a flat index x * A + a would land on another row).
        """
        check_indices(
            "SparsePOMDP.step", (s, 1, "state s"), (x, self.num_hidden, "hidden x"), (a, self.num_actions, "action a")
        )
        entry = self._rows[(s, x, a)] = self._build_row(int(x) * self.num_actions + int(a))
        return entry

    def _build_row(self, k: int):
        # Built inside the search loop, so plain Python (accumulate, list slices) rather than
        # numpy calls per row: ~3x faster for rows of one to six outcomes.
        x, a = divmod(k, self.num_actions)
        X, Tp, Op = self.num_hidden, self._Tp, self._Op
        r = self._Rl[x][a]
        outs, probs = [], []
        lo, hi = Tp[k], Tp[k + 1]
        for x2, p in zip(self._Ti[lo:hi].tolist(), self._Td[lo:hi].tolist()):
            done = self._terml[x2]
            row = a * X + x2
            olo, ohi = Op[row], Op[row + 1]
            for o, q in zip(self._Oi[olo:ohi].tolist(), self._Od[olo:ohi].tolist()):
                outs.append((0, x2, r, done, o))
                probs.append(p * q)
        cum = list(accumulate(probs))
        cum[-1] = 1.0
        return outs, cum

    def step(self, s: int, x: int, a: int, rng: FastRNG):
        """Sample ``(s', x', r, done, o)`` with ``s' = 0``.

        Raises:
            IndexRangeError: ``s != 0``, or ``x`` / ``a`` outside ``[0, X)`` / ``[0, A)``.
        """
        try:
            entry = self._rows[s, x, a]
        except KeyError:
            entry = self._new_row(s, x, a)
        outs = entry[0]
        if len(outs) == 1:
            return outs[0]
        return outs[bisect_right(entry[1], rng.random())]

    def step_batch(self, s: np.ndarray, x: np.ndarray, a: np.ndarray, rng: np.random.Generator):
        """Vectorised step without observations: ``(s', x', r, done)`` arrays shaped like ``x``.

        Unchecked (the engine's batched rollouts draw legal actions); indices must be in range.
        """
        if self._flat is None:
            # Row r's cumulative shifted by r: one searchsorted serves every row.
            T = self.T
            rows = np.repeat(np.arange(T.shape[0]), np.diff(T.indptr))
            cum = np.cumsum(T.data)
            row_start = np.concatenate(([0.0], cum))[T.indptr[:-1]]
            within = cum - row_start[rows]
            last = T.indptr[1:] - 1
            within[last[np.diff(T.indptr) > 0]] = 1.0
            self._flat = within + rows
        x = np.asarray(x)
        a = np.asarray(a)
        r = x * self.num_actions + a
        j = np.searchsorted(self._flat, r + rng.random(r.shape), side="right")
        j = np.minimum(j, self.T.indptr[r + 1] - 1)
        x2 = self.T.indices[j].astype(np.int64)
        return np.zeros_like(x2), x2, self.R[x, a], self.terminal_hidden[x2]

    def legal_table(self):
        """``(table (1, A), counts (1,))`` of legal actions, for vectorised rollouts."""
        return legal_table(self._actions, self.num_actions)

    def lower(self):
        """This model as arrays for the compiled search (family "tabular", hidden kind "categorical").

        The rows are :meth:`step`'s joint outcomes in the same order and with the same cumulative
        probabilities, built with numpy from the CSR tables (hybridsa/models/sparse_lowering.py).
        """
        from hybridsa.models.sparse_lowering import lower_sparse

        return lower_sparse(self)

    # ----- explicit model (beliefs) -----
    def transition_block(self, a: int) -> sp.csr_matrix:
        """P(x' | x, a) as CSR (X, X) (cached)."""
        M = self._blocks.get(a)
        if M is None:  # only valid actions are cached (T[-1::A] would be one wrong row)
            check_indices("SparsePOMDP.transition_block", (a, self.num_actions, "action a"))
            M = self._blocks[a] = self.T[a :: self.num_actions].tocsr()
        return M

    def observation_column(self, a: int, o: int) -> np.ndarray:
        """P(o | a, x') for every x', shape (X,) (cached per (a, o); read-only)."""
        col = self._ocol.get((a, o))
        if col is None:
            check_indices(
                "SparsePOMDP.observation_column",
                (a, self.num_actions, "action a"),
                (o, self.num_observations, "observation o"),
            )
            X = self.num_hidden
            col = self.O[a * X : (a + 1) * X, [o]].toarray().ravel()
            col.setflags(write=False)
            self._ocol[(a, o)] = col
        return col

    def likelihood(self, s: int, a: int, s2: int, o=None) -> sp.csr_matrix:
        """``L[x, x'] = P(x', o | x, a)`` as CSR (X, X); cached per argument tuple."""
        if o is None:
            raise ModelError("a POMDP likelihood needs the observation o")
        key = (s, a, s2, o)
        L = self._lik_cache.get(key)
        if L is None:  # valid keys only are cached: a miss checks the call
            check_indices("SparsePOMDP.likelihood", (s, 1, "state s"), (s2, 1, "next state s2"))
            L = (self.transition_block(a) @ sp.diags(self.observation_column(a, o))).tocsr()
            L.eliminate_zeros()
            self._lik_cache[key] = L
        return L

    def predictive(self, s: int, a: int, belief) -> list[tuple]:
        """All ``(0, o, prob)`` with positive probability under a belief with ``.probs`` (X,)."""
        X = self.num_hidden
        nxt = self.transition_block(a).T @ np.asarray(belief.probs)  # (X',)
        po = self.O[a * X : (a + 1) * X].T @ nxt  # (Z,)
        return [(0, int(z), float(po[z])) for z in np.flatnonzero(po > 0)]

    def expected_reward(self, s: int, a: int, belief) -> float:
        """``sum_x b(x) R[x, a]``."""
        if not 0 <= a < self.num_actions:  # R[:, -1] would be the last action's column
            check_indices("SparsePOMDP.expected_reward", (a, self.num_actions, "action a"))
        return float(np.asarray(belief.probs) @ self.R[:, a])

    def is_terminal(self, s: int) -> bool:
        return False

    # ----- conversions and accounting -----
    def nbytes(self) -> int:
        """Bytes held by the CSR tables and R (not the lazily built Python outcome rows)."""
        return int(sum(M.data.nbytes + M.indices.nbytes + M.indptr.nbytes for M in (self.T, self.O)) + self.R.nbytes)

    def to_dense(self):
        """The same POMDP as a :class:`TabularPOMDP` (S = 1); only for small models.

        ``terminal_hidden`` has no dense counterpart (TabularPOMDP ends episodes on observable
        states), so it must be all False.
        """
        from hybridsa.models.pomdp import TabularPOMDP

        if self.terminal_hidden.any():
            raise ModelError("to_dense cannot carry terminal hidden states")
        X, A, Z = self.num_hidden, self.num_actions, self.num_observations
        T = self.T.toarray().reshape(1, X, A, 1, X)
        O = self.O.toarray().reshape(A, 1, X, Z)
        return TabularPOMDP(T, self.R.reshape(1, X, A), O, discount=self.discount, names=self.names)

    @classmethod
    def from_dense(cls, model) -> SparsePOMDP:
        """The sparse form of a :class:`TabularPOMDP` with one observable state."""
        if model.num_states != 1 or model.O is None:
            raise ModelError("from_dense needs a TabularPOMDP with one observable state and an O table")
        X, A, Z = model.num_hidden, model.num_actions, model.num_observations
        return cls(
            sp.csr_matrix(model.T.reshape(X * A, X)),
            model.R.reshape(X, A),
            sp.csr_matrix(model.O.reshape(A * X, Z)),
            discount=model.discount,
            names=model.names,
        )
