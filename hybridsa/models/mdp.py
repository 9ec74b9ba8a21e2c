"""Tabular MDPs, validated at construction.

A ``TabularMDP`` is the autonomy-only model of Ch.7 (its value table is the bidding horizon
value), the Feng et al. baselines of Ch.4, and the test bed of the MCTS engine.  It also
implements the generative :class:`hybridsa.types.Model` contract with a trivial hidden part
(``x`` is ignored), so the one MCTS engine can plan in it directly.
"""

from __future__ import annotations

from bisect import bisect_right
from collections.abc import Callable, Sequence

import numpy as np

from hybridsa.types import FastRNG, ModelError, bad_indices

ROW_TOL = 1e-9


def validate_stochastic(
    T: np.ndarray, what: str, index_names: Sequence[str] = (), where: Callable[[tuple[int, ...]], str] | None = None
) -> None:
    """Check that ``T[..., :]`` are probability rows: entries in [0,1], rows summing to 1.

    Args:
        T: array whose last axis is the outcome axis.
        what: the name used in the error (e.g. "T").
        index_names: names of the leading axes, for the message (e.g. ("s", "a")).
        where: optional ``row index -> label`` that names a row in the model's own terms (e.g.
            "operator 'human', profile 'tired', state W2"); it replaces ``what`` + index names.

    Raises:
        ModelError: naming the first offending row and by how much it fails.
    """
    bad = np.argwhere(~np.isfinite(T) | (T < 0) | (T > 1))
    if len(bad):
        idx = tuple(int(i) for i in bad[0])
        kind = "not finite" if not np.isfinite(T[idx]) else "not a probability in [0, 1]"
        if where is not None:
            raise ModelError(f"{where(idx[:-1])}: entry {float(T[idx])!r} for outcome {idx[-1]} is {kind}")
        raise ModelError(f"{what}{list(idx)} = {float(T[idx])!r} is {kind}")
    sums = T.sum(axis=-1)
    bad = np.argwhere(np.abs(sums - 1.0) > ROW_TOL)
    if len(bad):
        idx = tuple(int(i) for i in bad[0])
        if where is not None:
            label = f"{where(idx)}: row"
        else:
            label = f"{what} row ({', '.join(f'{n}={i}' for n, i in zip(index_names, idx))})"
        raise ModelError(
            f"{label} sums to {float(sums[idx])!r}, not 1 (off by {sums[idx] - 1.0:+.3g}; tolerance {ROW_TOL})"
        )


class CumulativeSampler:
    """Inverse-CDF sampling from many small categorical rows, scalar and vectorised.

    Args:
        P: array (R, K) of probability rows.
    """

    def __init__(self, P: np.ndarray):
        P = np.asarray(P, dtype=float)
        self.num_rows, self.num_outcomes = P.shape
        # Scalar path: per row, the outcomes with non-zero mass and their cumulative sums.
        self._outcomes: list[list[int]] = []
        self._cum: list[list[float]] = []
        for row in P:
            nz = np.flatnonzero(row > 0)
            cum = np.cumsum(row[nz])
            cum[-1] = 1.0  # guard against the last cumulative being 1 - 1e-16
            self._outcomes.append(nz.tolist())
            self._cum.append(cum.tolist())
        # Vectorised path: row r's cumulative shifted by r, so one searchsorted serves all rows.
        cum = np.cumsum(P, axis=1)
        cum[:, -1] = 1.0
        self._flat = (cum + np.arange(self.num_rows)[:, None]).ravel()

    def sample(self, row: int, rng: FastRNG) -> int:
        """One outcome index of row ``row``."""
        outs = self._outcomes[row]
        if len(outs) == 1:
            return outs[0]
        return outs[bisect_right(self._cum[row], rng.random())]

    def sample_batch(self, rows: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        """Outcome indices, shape like ``rows``, one independent draw per entry."""
        u = rng.random(rows.shape)
        flat = np.searchsorted(self._flat, rows + u, side="right")
        # searchsorted can land on a zero-probability outcome only at float ties; clip to the row.
        return np.minimum(flat - rows * self.num_outcomes, self.num_outcomes - 1)


class TabularMDP:
    """A finite MDP with validated transitions.

    Args:
        T: array (S, A, S): T[s, a, s'] = P(s' | s, a).
        R: array (S, A) expected reward, or (S, A, S) reward on the transition.
        discount: gamma in [0, 1]; 1 needs absorbing terminal states (SSP).
        terminal: boolean mask (S,) or indices of absorbing states (no reward follows).
        legal: optional boolean mask (S, A) of legal actions (default all legal).
        state_names / action_names: optional labels used in messages.

    Raises:
        ModelError: on shape mismatch, a non-probability entry or a row not summing to 1,
            naming the (s, a).
    """

    def __init__(self, T, R, discount: float = 1.0, terminal=None, legal=None, state_names=None, action_names=None):
        T = np.asarray(T, dtype=float)
        R = np.asarray(R, dtype=float)
        if T.ndim != 3 or T.shape[0] != T.shape[2]:
            raise ModelError(f"T must have shape (S, A, S), got {T.shape}")
        S, A, _ = T.shape
        if R.shape == (S, A, S):
            R = (T * R).sum(axis=2)
        if R.shape != (S, A):
            raise ModelError(f"R must have shape (S, A)=({S}, {A}) or (S, A, S), got {R.shape}")
        if not np.all(np.isfinite(R)):
            raise ModelError("R has non-finite entries")
        if not 0.0 <= discount <= 1.0:
            raise ModelError(f"discount must lie in [0, 1], got {discount}")
        validate_stochastic(T, "T", ("s", "a"))
        term = np.zeros(S, dtype=bool)
        if terminal is not None:
            terminal = np.asarray(terminal)
            if terminal.dtype == bool:
                if terminal.shape != (S,):
                    raise ModelError(f"terminal mask must have shape ({S},), got {terminal.shape}")
                term = terminal.copy()
            else:
                term[terminal.astype(int)] = True
        legal = np.ones((S, A), dtype=bool) if legal is None else np.asarray(legal, dtype=bool)
        if legal.shape != (S, A):
            raise ModelError(f"legal mask must have shape ({S}, {A}), got {legal.shape}")
        empty = np.flatnonzero(~legal.any(axis=1) & ~term)
        if len(empty):
            raise ModelError(f"state {int(empty[0])} is not terminal but has no legal action")
        self.T, self.R, self.discount, self.terminal, self.legal = T, R, float(discount), term, legal
        self.num_states, self.num_actions = S, A
        self.state_names = list(state_names) if state_names is not None else list(range(S))
        self.action_names = list(action_names) if action_names is not None else list(range(A))
        self._actions = [tuple(int(a) for a in np.flatnonzero(legal[s])) or (0,) for s in range(S)]
        self._sampler = CumulativeSampler(T.reshape(S * A, S))
        self._R = R.tolist()
        self._term = term.tolist()
        # (outcomes, cumulative, reward) by (s, a): a bad index misses instead of wrapping (bounds.py)
        smp = self._sampler
        self._row_of = {
            (s, a): (smp._outcomes[s * A + a], smp._cum[s * A + a], self._R[s][a]) for s in range(S) for a in range(A)
        }

    def actions(self, s: int) -> tuple[int, ...]:
        """Legal actions in ``s``."""
        return self._actions[s]

    def is_terminal(self, s: int) -> bool:
        return self._term[s]

    def step(self, s: int, x, a: int, rng: FastRNG):
        """Sample ``(s', x, r, done, s')``; the hidden part ``x`` is carried unchanged.

        Raises:
            IndexRangeError: ``s`` or ``a`` outside ``[0, S)`` / ``[0, A)``.
        """
        try:
            outs, cum, r = self._row_of[s, a]
        except KeyError:
            raise bad_indices(
                "TabularMDP.step", (s, self.num_states, "state s"), (a, self.num_actions, "action a")
            ) from None
        s2 = outs[0] if len(outs) == 1 else outs[bisect_right(cum, rng.random())]
        return s2, x, r, self._term[s2], s2

    def step_batch(self, s: np.ndarray, x: np.ndarray, a: np.ndarray, rng: np.random.Generator):
        """Vectorised step over arrays of equal shape: returns ``(s', x, r, done)`` (unchecked indices)."""
        s2 = self._sampler.sample_batch(s * self.num_actions + a, rng)
        return s2, x, self.R[s, a], self.terminal[s2]

    def legal_table(self) -> tuple[np.ndarray, np.ndarray]:
        """``(table (S, A), counts (S,))``: legal actions of s padded, for vectorised rollouts."""
        return legal_table(self._actions, self.num_actions)

    def lower(self):
        """This MDP as arrays for the compiled search (family "tabular", X = 1, x ignored, o = s')."""
        from hybridsa.models.lowered import build_lowered

        S, A = self.num_states, self.num_actions
        rows = []
        for s in range(S):
            for a in range(A):
                outs, cum = self._sampler._outcomes[s * A + a], self._sampler._cum[s * A + a]
                probs = np.diff(cum, prepend=0.0)
                rows.append(
                    [(s2, 0, s2, float(self.R[s, a]), bool(self.terminal[s2]), float(p)) for s2, p in zip(outs, probs)]
                )
        return build_lowered("tabular", "ignored", S, 1, A, S, 0, self.discount, self._actions, self.terminal, rows)


def legal_table(actions_per_state: Sequence[Sequence[int]], num_actions: int):
    """Pad per-state legal action lists into a table for uniform vectorised sampling.

    Returns:
        ``(table, counts)``: table (S, A) whose first counts[s] entries are s's legal actions.
    """
    S = len(actions_per_state)
    table = np.zeros((S, num_actions), dtype=np.int64)
    counts = np.zeros(S, dtype=np.int64)
    for s, acts in enumerate(actions_per_state):
        table[s, : len(acts)] = acts
        counts[s] = len(acts)
    return table, counts
