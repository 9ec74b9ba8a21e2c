"""Tabular POMDPs / MOMDPs with an observable part ``s`` and a hidden part ``x``.

The joint dynamics are ``P(s', x' | s, x, a)`` and the observation ``o ~ P(o | a, s', x')``.
When no observation model is given, the observation is ``s'`` (the MOMDP case of Ch.4/6).
Tiger is the special case with a single observable state.

The model doubles as the *hidden model* of :class:`hybridsa.beliefs.CategoricalBelief`:
``likelihood(s, a, s2, o)`` returns the matrix ``L[x, x'] = P(s2, x', o | s, x, a)``.
"""

from __future__ import annotations

from bisect import bisect_right

import numpy as np

from hybridsa.models.mdp import CumulativeSampler, legal_table, validate_stochastic
from hybridsa.types import FastRNG, ModelError, bad_indices, check_indices


class TabularPOMDP:
    """A finite MOMDP/POMDP.

    Args:
        T: array (S, X, A, S, X): P(s', x' | s, x, a).
        R: array (S, X, A): expected immediate reward.
        O: optional array (A, S, X, Z): P(o | a, s', x'); None means the observation is s'.
        discount: gamma in [0, 1].
        terminal: optional boolean mask (S,) of absorbing observable states.
        legal: optional boolean mask (S, A) of legal actions.
        names: optional dict of label lists: "states", "hidden", "actions", "observations".

    Raises:
        ModelError: naming the (s, x, a) row (or (a, s', x') observation row) that is malformed.
    """

    def __init__(self, T, R, O=None, discount: float = 1.0, terminal=None, legal=None, names=None):
        T = np.asarray(T, dtype=float)
        R = np.asarray(R, dtype=float)
        if T.ndim != 5 or T.shape[0] != T.shape[3] or T.shape[1] != T.shape[4]:
            raise ModelError(f"T must have shape (S, X, A, S, X), got {T.shape}")
        S, X, A = T.shape[:3]
        if R.shape != (S, X, A):
            raise ModelError(f"R must have shape (S, X, A)=({S}, {X}, {A}), got {R.shape}")
        if not np.all(np.isfinite(R)):
            raise ModelError("R has non-finite entries")
        if not 0.0 <= discount <= 1.0:
            raise ModelError(f"discount must lie in [0, 1], got {discount}")
        validate_stochastic(T.reshape(S, X, A, S * X), "T", ("s", "x", "a"))
        if O is not None:
            O = np.asarray(O, dtype=float)
            if O.ndim != 4 or O.shape[:3] != (A, S, X):
                raise ModelError(f"O must have shape (A, S, X, Z)=({A}, {S}, {X}, Z), got {O.shape}")
            validate_stochastic(O, "O", ("a", "s'", "x'"))
        term = np.zeros(S, dtype=bool) if terminal is None else np.asarray(terminal, dtype=bool)
        legal = np.ones((S, A), dtype=bool) if legal is None else np.asarray(legal, dtype=bool)
        if term.shape != (S,) or legal.shape != (S, A):
            raise ModelError(f"terminal must be ({S},) and legal ({S}, {A}); got {term.shape}, {legal.shape}")
        self.T, self.R, self.O, self.discount = T, R, O, float(discount)
        self.terminal, self.legal = term, legal
        self.num_states, self.num_hidden, self.num_actions = S, X, A
        self.num_observations = S if O is None else O.shape[3]
        self.names = dict(names or {})
        self._actions = [tuple(int(a) for a in np.flatnonzero(legal[s])) or (0,) for s in range(S)]
        self._trans = CumulativeSampler(T.reshape(S * X * A, S * X))
        self._rows = self._outcome_rows()
        # step looks rows up by (s, x, a): an index out of range misses (a flat index would
        # wrap or land on another state's row) at no cost to the hot path (hybridsa/types.py, "index range checks")
        self._row_of = {
            (s, x, a): self._rows[(s * X + x) * A + a] for s in range(S) for x in range(X) for a in range(A)
        }
        self._lik_cache: dict = {}

    def _outcome_rows(self) -> list:
        """Per (s, x, a): the possible full step results and their cumulative probabilities.

        Sampling ``(s', x', o)`` jointly with one bisect over prebuilt result tuples makes
        ``step`` one random draw and no arithmetic (~2x faster than two chained draws).
        """
        S, X, A = self.num_states, self.num_hidden, self.num_actions
        rows = []
        for s in range(S):
            for x in range(X):
                for a in range(A):
                    p = self.T[s, x, a]  # (S', X')
                    outs, probs = [], []
                    for s2, x2 in zip(*np.nonzero(p)):
                        base = (int(s2), int(x2), float(self.R[s, x, a]), bool(self.terminal[s2]))
                        if self.O is None:
                            outs.append(base + (int(s2),))
                            probs.append(p[s2, x2])
                        else:
                            for o in np.flatnonzero(self.O[a, s2, x2]):
                                outs.append(base + (int(o),))
                                probs.append(p[s2, x2] * self.O[a, s2, x2, o])
                    cum = np.cumsum(probs)
                    cum[-1] = 1.0
                    rows.append((outs, cum.tolist()))
        return rows

    # ----- generative model (hot path) -----
    def actions(self, s: int) -> tuple[int, ...]:
        """Legal actions in observable state ``s``."""
        return self._actions[s]

    def step(self, s: int, x: int, a: int, rng: FastRNG):
        """Sample ``(s', x', r, done, o)``.

        Raises:
            IndexRangeError: ``s``, ``x`` or ``a`` outside ``[0, S)``, ``[0, X)``, ``[0, A)``.
        """
        try:  # a subscript in try costs less than .get() and a None test (Python 3.11)
            outs, cum = self._row_of[s, x, a]
        except KeyError:
            raise self._bad(s, x, a) from None
        if len(outs) == 1:
            return outs[0]
        return outs[bisect_right(cum, rng.random())]

    def _bad(self, s, x, a):
        return bad_indices(
            "TabularPOMDP.step",
            (s, self.num_states, "state s"),
            (x, self.num_hidden, "hidden x"),
            (a, self.num_actions, "action a"),
        )

    def step_batch(self, s: np.ndarray, x: np.ndarray, a: np.ndarray, rng: np.random.Generator):
        """Vectorised step without observations: returns ``(s', x', r, done)`` arrays.

        Unchecked (the engine's batched rollouts draw legal actions from :meth:`legal_table`);
        indices must be in range.
        """
        X, A = self.num_hidden, self.num_actions
        j = self._trans.sample_batch((s * X + x) * A + a, rng)
        s2, x2 = np.divmod(j, X)
        return s2, x2, self.R[s, x, a], self.terminal[s2]

    def legal_table(self):
        """``(table (S, A), counts (S,))`` of legal actions, for vectorised rollouts."""
        return legal_table(self._actions, self.num_actions)

    def lower(self):
        """This model as arrays for the compiled search (family "tabular"; hybridsa/models/lowered.py).

        Rows are the prebuilt joint outcomes of :meth:`step`, in the same order; the observation
        id is ``s'`` without an O model and the observation index with one.
        """
        from hybridsa.models.lowered import build_lowered

        rows = [
            [(s2, x2, o, r, done, float(p)) for (s2, x2, r, done, o), p in zip(outs, np.diff(cum, prepend=0.0))]
            for outs, cum in self._rows
        ]
        return build_lowered(
            "tabular",
            "categorical",
            self.num_states,
            self.num_hidden,
            self.num_actions,
            self.num_observations,
            0,
            self.discount,
            self._actions,
            self.terminal,
            rows,
        )

    # ----- explicit model (beliefs and exact solvers) -----
    def likelihood(self, s: int, a: int, s2: int, o=None) -> np.ndarray:
        """``L[x, x'] = P(s2, x', o | s, x, a)``, shape (X, X); cached per argument tuple."""
        key = (s, a, s2, o)
        L = self._lik_cache.get(key)
        if L is None:  # only valid keys are cached, so checking here checks every call
            self._check(s, a, "likelihood", s2)
            L = self.T[s, :, a, s2, :].copy()
            if self.O is not None:
                if o is None:
                    raise ModelError("this model has an observation model: pass the observation o")
                check_indices("TabularPOMDP.likelihood", (o, self.num_observations, "observation o"))
                L *= self.O[a, s2, :, o][None, :]
            L.setflags(write=False)
            self._lik_cache[key] = L
        return L

    def predictive(self, s: int, a: int, belief) -> list[tuple]:
        """All ``(s2, o, prob)`` with positive probability under ``belief`` (a CategoricalBelief).

        This and :meth:`expected_reward` make the model *explicit* for the exact solver.
        """
        self._check(s, a, "predictive")
        b = belief.probs
        joint = np.einsum("x,xsy->sy", b, self.T[s, :, a, :, :])  # (S', X')
        out = []
        for s2 in np.flatnonzero(joint.sum(axis=1) > 0):
            if self.O is None:
                out.append((int(s2), int(s2), float(joint[s2].sum())))
            else:
                po = joint[s2] @ self.O[a, s2]  # (Z,)
                out.extend((int(s2), int(z), float(po[z])) for z in np.flatnonzero(po > 0))
        return out

    def expected_reward(self, s: int, a: int, belief) -> float:
        """``sum_x b(x) R[s, x, a]``."""
        self._check(s, a, "expected_reward")
        return float(belief.probs @ self.R[s, :, a])

    def _check(self, s, a, where: str, s2=0) -> None:
        """Range checks of the explicit-model calls (numpy would wrap a negative index).

        Chained comparisons first (~50 ns: the exact solver calls these in its loops); the
        message is built only on failure.
        """
        S = self.num_states
        if not (0 <= s < S and 0 <= a < self.num_actions and 0 <= s2 < S):
            raise bad_indices(
                f"TabularPOMDP.{where}", (s, S, "state s"), (a, self.num_actions, "action a"), (s2, S, "next state s2")
            )

    def is_terminal(self, s: int) -> bool:
        return bool(self.terminal[s])

    def known_hidden_mdp(self):
        """The fully observable MDP over joint ``(s, x)`` states (index ``s * X + x``): the oracle
        that knows the hidden state (and, for POMDPs, ignores observations)."""
        from hybridsa.models.mdp import TabularMDP

        S, X, A = self.num_states, self.num_hidden, self.num_actions
        T = self.T.reshape(S * X, A, S * X)  # axes (s, x), a, (s2, x2) are already adjacent
        R = self.R.reshape(S * X, A)
        term = np.repeat(self.terminal, X)
        legal = np.repeat(self.legal, X, axis=0)
        return TabularMDP(T, R, discount=self.discount, terminal=term, legal=legal)
