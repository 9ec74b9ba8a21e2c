"""The built-in leaf evaluators and the uniform prior (the contract they follow: hybridsa/planners/search/plugins.py).

A leaf evaluator estimates the return from a newly expanded node.  The engine calls
``evaluate(s, x, depth_left, rng)``, where ``x`` is the hidden state of the current simulation
(root-sampled, as POMCP/BAMCP do).  Those that compile say so through ``lower``: RandomRollout and ValueTable here,
PolicyTableRollout (policy_table.py) and GoalDistance (goal_distance.py).
"""

from __future__ import annotations

from collections.abc import Callable, Hashable, Sequence
from typing import Any

import numpy as np

from hybridsa.planners.search.plugins import ActionPrior, LeafEvaluator
from hybridsa.types import FastRNG

__all__ = [
    "ActionPrior",
    "LeafEvaluator",
    "PolicyRollout",
    "RandomRollout",
    "UniformPrior",
    "ValueFunction",
    "ValueTable",
]


class RandomRollout(LeafEvaluator):
    """Uniformly random legal actions for ``depth_left`` steps (POMCP's default rollout).

    When the model offers ``step_batch`` and ``legal_table`` and the states are integers, the
    returns are drawn in vectorised batches per ``(s, x, depth_left)`` and handed out one at a
    time.  Each is an independent sample of the same random-policy return, so the estimator is
    unchanged while the per-rollout cost drops from ~depth Python steps to well under one
    (benchmarks/peers/peer_pomdp_py.py measures it).  The batch per key starts small and doubles, so
    rarely-seen keys cost little.

    Args:
        batched: "auto" (use batches when the model supports them), True, or False.
        max_batch: the largest batch drawn at once for one key.
    """

    def __init__(self, batched: bool | str = "auto", max_batch: int = 4096, first_batch: int = 16):
        self.batched, self.max_batch, self.first_batch = batched, max_batch, first_batch

    def bind(self, model, discount, np_rng):
        super().bind(model, discount, np_rng)
        can = hasattr(model, "step_batch") and hasattr(model, "legal_table")
        if self.batched is True and not can:
            raise ValueError(f"{type(model).__name__} has no step_batch/legal_table: cannot batch rollouts")
        self._use_batch = bool(can and self.batched)
        if self._use_batch:
            self._table, self._counts = model.legal_table()
        self._buffers: dict = {}
        self._sizes: dict = {}

    def evaluate(self, s, x, depth_left, rng):
        if depth_left <= 0:
            return 0.0
        if self._use_batch and type(x) is int and type(s) is int:
            key = (s, x, depth_left)
            buf = self._buffers.get(key)
            if not buf:
                size = self._sizes.get(key, self.first_batch)
                self._sizes[key] = min(2 * size, self.max_batch)
                buf = self._buffers[key] = self._batch(s, x, depth_left, size)
            return buf.pop()
        return self._sequential(s, x, depth_left, rng)

    def lower(self, lowered):
        """The kernel's uniformly random rollout (RANDOM)."""
        if not self.evaluates_as(RandomRollout):
            return None
        from hybridsa.planners.search.compiled.evaluators import random_twin  # numba: compiled use only

        return random_twin()

    def _sequential(self, s, x, depth_left, rng):
        actions, step, gamma = self.model.actions, self.model.step, self.discount
        ret, disc = 0.0, 1.0
        for _ in range(depth_left):
            acts = actions(s)
            s, x, r, done, _ = step(s, x, acts[int(rng.random() * len(acts))], rng)
            ret += disc * r
            if done:
                break
            disc *= gamma
        return ret

    def _batch(self, s: int, x: int, depth: int, n: int) -> list[float]:
        rng, table, counts = self.np_rng, self._table, self._counts
        S = np.full(n, s, dtype=np.int64)
        X = np.full(n, x, dtype=np.int64)
        ret = np.zeros(n)
        alive = np.ones(n, dtype=bool)
        disc = 1.0
        for _ in range(depth):
            a = table[S, (rng.random(n) * counts[S]).astype(np.int64)]
            S, X, r, done = self.model.step_batch(S, X, a, rng)
            ret += np.where(alive, disc * r, 0.0)
            alive &= ~done
            if not alive.any():
                break
            disc *= self.discount
        return ret.tolist()


class PolicyRollout(LeafEvaluator):
    """Roll out a given policy ``policy(s, x, rng) -> action`` for ``depth_left`` steps."""

    def __init__(self, policy: Callable[[Hashable, Any, FastRNG], int]):
        self.policy = policy

    def evaluate(self, s, x, depth_left, rng):
        step, gamma, policy = self.model.step, self.discount, self.policy
        ret, disc = 0.0, 1.0
        for _ in range(depth_left):
            s, x, r, done, _ = step(s, x, policy(s, x, rng), rng)
            ret += disc * r
            if done:
                break
            disc *= gamma
        return ret


class ValueFunction(LeafEvaluator):
    """A value callable ``fn(s, x, depth_left) -> float`` used instead of a rollout."""

    def __init__(self, fn: Callable[[Hashable, Any, int], float]):
        self.fn = fn

    def evaluate(self, s, x, depth_left, rng):
        return float(self.fn(s, x, depth_left)) if depth_left > 0 else 0.0


class ValueTable(LeafEvaluator):
    """A value table ``V[s]`` (shape (S,)) or ``V[s, x]`` (shape (S, X)), e.g. from value iteration."""

    def __init__(self, V):
        V = np.asarray(V, dtype=float)
        if V.ndim not in (1, 2):
            raise ValueError(f"value table must be (S,) or (S, X), got shape {V.shape}")
        self.V, self._rows = V, V.tolist()

    def evaluate(self, s, x, depth_left, rng):
        if depth_left <= 0:
            return 0.0
        row = self._rows[s]
        return row[x] if self.V.ndim == 2 else row

    def lower(self, lowered):
        """The same table in the kernel (VALUE); None when its shape does not fit ``lowered``."""
        if not self.evaluates_as(ValueTable):
            return None
        from hybridsa.planners.search.compiled.evaluators import value_twin

        return value_twin(self.V, lowered)


class UniformPrior(ActionPrior):
    """Equal prior mass on every legal action (PUCT with no knowledge); the kernel's uniform PUCT prior."""

    def probabilities(self, s, actions: Sequence[int], belief, depth: int) -> list[float]:
        return [1.0 / len(actions)] * len(actions)

    def lower(self) -> str | None:
        return "uniform" if type(self).probabilities is UniformPrior.probabilities else None
