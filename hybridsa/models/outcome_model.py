"""Generative MOMDPs defined by one exact outcome function, ``outcomes(s, x, a)``.

A domain such as RockSample or Tag writes its dynamics once, as the list of
``(probability, (s', x', r, done, o))`` of one step.  This base class derives from it:

* ``step``: one draw from a per-(s, x, a) cumulative list, built the first time the row is used
  (the same hot path as TabularPOMDP, without a dense table);
* ``likelihood(s, a, s2, o)``: the sparse (X, X) matrix ``L[x, x'] = P(s2, x', o | s, x, a)`` that
  :class:`~hybridsa.beliefs.CategoricalBelief` updates with;
* ``to_sparse_pomdp``: the flat standard POMDP over joint hidden states ``(s, x)`` (plus one
  absorbing terminal state), as the classic ``.pomdp`` files state these problems.

The observation ``o`` must determine ``s'`` (the search tree is keyed by it): domains encode
``o = s' * num_signals + signal``.
"""

from __future__ import annotations

from bisect import bisect_right
from itertools import accumulate

import numpy as np
import scipy.sparse as sp

from hybridsa.types import FastRNG, ModelError, check_indices


class OutcomeModel:
    """Base class; subclasses set ``num_states, num_hidden, num_actions, num_signals, discount``
    and implement ``actions(s)`` and ``outcomes(s, x, a)``."""

    num_states: int
    num_hidden: int
    num_actions: int
    num_signals: int
    discount: float

    def _init_cache(self) -> None:
        self._rows: dict = {}
        self._lik: dict = {}

    @property
    def num_observations(self) -> int:
        return self.num_states * self.num_signals

    def outcomes(self, s: int, x: int, a: int) -> list[tuple[float, tuple]]:
        """All ``(p, (s', x', r, done, o))`` with p > 0 (summing to 1)."""
        raise NotImplementedError

    def _row(self, s: int, x: int, a: int):
        # The only path to a row step has not seen: rows are cached by (s, x, a), so this check
        # covers every step for free (a flat index (s * X + x) * A + a could land on another row).
        check_indices(
            f"{type(self).__name__}.step",
            (s, self.num_states, "state s"),
            (x, self.num_hidden, "hidden x"),
            (a, self.num_actions, "action a"),
        )
        outs = self.outcomes(s, x, a)
        probs = [p for p, _ in outs]
        cum = list(accumulate(probs))  # plain Python: rows are short and built in the search loop
        if abs(cum[-1] - 1.0) > 1e-9 or min(probs) <= 0.0:
            raise ModelError(
                f"{type(self).__name__}.outcomes(s={s}, x={x}, a={a}) is not a distribution "
                f"(sum {cum[-1]!r}, min {min(probs)!r})"
            )
        cum[-1] = 1.0
        row = ([o for _, o in outs], cum)
        self._rows[(s, x, a)] = row
        return row

    def step(self, s: int, x: int, a: int, rng: FastRNG):
        """Sample ``(s', x', r, done, o)``.

        Raises:
            IndexRangeError: ``s``, ``x`` or ``a`` outside ``[0, S)``, ``[0, X)``, ``[0, A)``.
        """
        try:
            row = self._rows[s, x, a]
        except KeyError:
            row = self._row(s, x, a)
        outs = row[0]
        if len(outs) == 1:
            return outs[0]
        return outs[bisect_right(row[1], rng.random())]

    def lower(self):
        """This model as arrays for the compiled search (family "tabular", categorical x).

        One row per ``(s, x, a)`` with ``a`` legal in ``s`` (illegal rows stay empty: the search
        never takes them); the outcomes are :meth:`outcomes` in its own order, so the compiled
        and the Python step draw the same outcome for the same uniform.  Terminal states get no
        rows.  Cost: one Python call per row (Tag: 4,205 rows, ~0.1 s); RockSample overrides
        this with a vectorised build.
        """
        from hybridsa.models.lowered import build_lowered

        S, X, A = self.num_states, self.num_hidden, self.num_actions
        terminal = np.asarray(self.terminal, dtype=bool)
        rows: list = [None] * (S * X * A)
        for s in range(S):
            if terminal[s]:
                continue
            for x in range(X):
                for a in self.actions(s):
                    rows[(s * X + x) * A + a] = [
                        (s2, x2, o, float(r), bool(d), float(p)) for p, (s2, x2, r, d, o) in self.outcomes(s, x, a)
                    ]
        return build_lowered(
            "tabular",
            "categorical",
            S,
            X,
            A,
            self.num_observations,
            0,
            self.discount,
            [self.actions(s) for s in range(S)],
            terminal,
            rows,
        )

    def likelihood(self, s: int, a: int, s2: int, o=None) -> sp.csr_matrix:
        """``L[x, x'] = P(s2, x', o | s, x, a)`` as CSR (X, X); cached per argument tuple."""
        key = (s, a, s2, o)
        L = self._lik.get(key)
        if L is None:  # only valid keys are cached
            check_indices(
                f"{type(self).__name__}.likelihood",
                (s, self.num_states, "state s"),
                (a, self.num_actions, "action a"),
                (s2, self.num_states, "next state s2"),
            )
            if o is not None:
                check_indices(f"{type(self).__name__}.likelihood", (o, self.num_observations, "observation o"))
            rows, cols, vals = [], [], []
            for x in range(self.num_hidden):
                for p, (t2, x2, _r, _d, oo) in self.outcomes(s, x, a):
                    if t2 == s2 and (o is None or oo == o):
                        rows.append(x)
                        cols.append(x2)
                        vals.append(p)
            X = self.num_hidden
            L = sp.csr_matrix((vals, (rows, cols)), shape=(X, X))
            self._lik[key] = L
        return L

    def to_sparse_pomdp(self, observe=None, states=None):
        """The flat standard POMDP: hidden ``j = index of (s, x)``, plus one absorbing terminal state.

        Args:
            observe: ``o -> flat observation index`` (default: ``o`` itself); e.g. RockSample's
                classic file keeps only the sensor signal, since moves are deterministic.
            states: the observable states to include (default every non-terminal one).

        Returns:
            ``(model, index)``: a :class:`~hybridsa.models.sparse_pomdp.SparsePOMDP` with
            ``terminal_hidden`` set on the last state, and ``index[(s, x)] -> j``.
        """
        from hybridsa.models.sparse_pomdp import SparsePOMDP

        observe = observe if observe is not None else (lambda o: o)
        X, A = self.num_hidden, self.num_actions
        states = list(range(self.num_states)) if states is None else list(states)
        index = {(s, x): i for i, (s, x) in enumerate((s, x) for s in states for x in range(X))}
        term = len(index)
        N = term + 1
        t_rows, t_cols, t_vals = [], [], []
        obs: dict = {}
        R = np.zeros((N, A))
        Zmax = 0
        for (s, x), i in index.items():
            for a in range(A):
                agg: dict = {}
                r_exp = 0.0
                for p, (s2, x2, r, done, o) in self.outcomes(s, x, a):
                    j = term if done else index[(s2, x2)]
                    z = 0 if done else observe(o)
                    agg[(j, z)] = agg.get((j, z), 0.0) + p
                    r_exp += p * r
                R[i, a] = r_exp
                nxt: dict = {}
                for (j, z), p in agg.items():
                    nxt[j] = nxt.get(j, 0.0) + p
                for j, p in nxt.items():
                    t_rows.append(i * A + a)
                    t_cols.append(j)
                    t_vals.append(p)
                for (j, z), p in agg.items():
                    # P(o | a, x') must not depend on x: check it as it is collected
                    q = p / nxt[j]
                    prev = obs.setdefault((a, j), {})
                    if prev.get(z, q) != q and abs(prev[z] - q) > 1e-12:
                        raise ModelError(f"cannot flatten: P(o | a={a}, x'={j}) depends on the previous state")
                    prev[z] = q
                    Zmax = max(Zmax, z + 1)
        for a in range(A):
            t_rows.append(term * A + a)
            t_cols.append(term)
            t_vals.append(1.0)
            obs[(a, term)] = {0: 1.0}
        o_rows, o_cols, o_vals = [], [], []
        for (a, j), dist in obs.items():
            for z, q in dist.items():
                o_rows.append(a * N + j)
                o_cols.append(z)
                o_vals.append(q)
        # x' never reached by (a, .) still needs an observation row: give it signal 0
        have = np.zeros(A * N, dtype=bool)
        have[o_rows] = True
        for r in np.flatnonzero(~have):
            o_rows.append(int(r))
            o_cols.append(0)
            o_vals.append(1.0)
        T = sp.csr_matrix((t_vals, (t_rows, t_cols)), shape=(N * A, N))
        O = sp.csr_matrix((o_vals, (o_rows, o_cols)), shape=(A * N, max(Zmax, 1)))
        terminal = np.zeros(N, dtype=bool)
        terminal[term] = True
        return SparsePOMDP(T, R, O, discount=self.discount, terminal_hidden=terminal), index
