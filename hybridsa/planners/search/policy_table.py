"""A rollout that follows a fixed action table: the lowerable form of ``PolicyRollout``.

``PolicyRollout`` takes any Python callable, which no compiled kernel can run; a table of
actions per observable state (and hidden index) is the same policy for a tabular model, and
both back ends run it (hybridsa/planners/search/compiled/evaluators.py has the compiled twin).
"""

from __future__ import annotations

import numpy as np

from hybridsa.planners.search.evaluators import LeafEvaluator


class PolicyTableRollout(LeafEvaluator):
    """Roll out ``table[s]`` (shape (S,)) or ``table[s, x]`` (shape (S, X)) for ``depth_left`` steps.

    Args:
        table: integer actions; every entry of a non-terminal state must be legal there.

    Raises:
        ValueError: a table that is not 1-D/2-D integer, or (at bind) of the wrong size or with
            an illegal action, naming the state.
    """

    def __init__(self, table):
        table = np.asarray(table)
        if table.ndim not in (1, 2) or not np.issubdtype(table.dtype, np.integer):
            raise ValueError(f"policy table must be an integer (S,) or (S, X) array, got {table.dtype} {table.shape}")
        self.table = table.astype(np.int64)
        self._rows = self.table.tolist()

    def bind(self, model, discount, np_rng):
        super().bind(model, discount, np_rng)
        S = getattr(model, "num_states", None)
        if S is not None and self.table.shape[0] != S:
            raise ValueError(f"policy table has {self.table.shape[0]} rows for a model with {S} states")
        X = getattr(model, "num_hidden", None)
        if self.table.ndim == 2 and X is not None and self.table.shape[1] != X:
            raise ValueError(f"policy table has {self.table.shape[1]} columns for {X} hidden states")
        terminal = getattr(model, "terminal", np.zeros(self.table.shape[0], dtype=bool))
        for s in range(self.table.shape[0]):
            if terminal[s]:
                continue
            legal = set(model.actions(s))
            bad = [int(a) for a in np.atleast_1d(self.table[s]) if int(a) not in legal]
            if bad:
                raise ValueError(f"policy table: action {bad[0]} is illegal in state {s} (legal: {sorted(legal)})")

    def evaluate(self, s, x, depth_left, rng):
        step, gamma, rows = self.model.step, self.discount, self._rows
        two_d = self.table.ndim == 2
        ret, disc = 0.0, 1.0
        for _ in range(depth_left):
            s, x, r, done, _ = step(s, x, rows[s][x] if two_d else rows[s], rng)
            ret += disc * r
            if done:
                break
            disc *= gamma
        return ret

    def lower(self, lowered):
        """The same table in the kernel (POLICY); None when its shape does not fit ``lowered``."""
        if not self.evaluates_as(PolicyTableRollout):
            return None
        from hybridsa.planners.search.compiled.evaluators import policy_twin  # numba: compiled use only

        return policy_twin(self.table, lowered)
