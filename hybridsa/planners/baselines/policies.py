"""Fixed policies (no search) behind the Planner contract, so the episode runner treats all alike."""

from __future__ import annotations

import time
from collections.abc import Hashable
from typing import Any, Protocol

import numpy as np

from hybridsa.types import PlanResult, make_rngs


class Policy(Protocol):
    def act(self, s: Hashable, belief: Any, rng: np.random.Generator) -> int: ...


class PolicyPlanner:
    """Adapts a belief-based ``Policy`` to the Planner contract (budget is ignored).

    Args:
        model: gives ``num_actions`` and ``actions(s)``.
        policy: an object with ``act(s, belief, rng) -> action``.
        seed: seed of the policy's random stream.
    """

    def __init__(self, model, policy: Policy, seed: int = 0):
        self.model, self.policy, self.seed = model, policy, seed
        self.np_rng, _ = make_rngs(seed)

    def plan(self, s, belief, budget=None, steps_left=None) -> PlanResult:
        t0 = time.perf_counter()
        a = int(self.policy.act(s, belief, self.np_rng))
        if a not in self.model.actions(s):
            raise ValueError(f"{type(self.policy).__name__} chose illegal action {a} in state {s!r}")
        A = self.model.num_actions
        return PlanResult(a, np.full(A, np.nan), np.zeros(A, dtype=np.int64), 0, time.perf_counter() - t0)

    def advance(self, a, o) -> None:
        pass

    def reset(self) -> None:
        # Policies that track their own state across an episode (the Ch.4 MDP baselines count
        # the human's tasks or sample a profile) clear it here.
        reset = getattr(self.policy, "reset", None)
        if reset is not None:
            reset()


class RandomPolicy:
    """Uniformly random legal action (needs the model for the legal set)."""

    def __init__(self, model):
        self.model = model

    def act(self, s, belief, rng) -> int:
        acts = self.model.actions(s)
        return int(acts[rng.integers(len(acts))])
