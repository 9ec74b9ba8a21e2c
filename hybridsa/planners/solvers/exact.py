"""Exact Bayes-optimal finite-horizon planning over the reachable belief tree.

The gold standard every planner and network is measured against.  It works for any model
that is *explicit* for its belief type, i.e. offers

* ``predictive(s, a, belief) -> [(s2, o, prob), ...]`` — the outcomes with positive
  posterior-predictive probability;
* ``expected_reward(s, a, belief) -> float``;
* ``is_terminal(s2) -> bool``, ``actions(s)``, ``discount``, ``num_actions``;

and any belief whose update is exact and which has a canonical ``key()`` (rounded normalised
parameters), so equal beliefs reached by different histories share one entry.
:class:`~hybridsa.models.pomdp.TabularPOMDP` + :class:`~hybridsa.beliefs.CategoricalBelief`
(Tiger, SO-SAS) is one such pair.

The solver first expands the reachable tree layer by layer with de-duplication — this is the
size check: it stops and refuses as soon as the entry count passes ``max_entries``, naming the
size and the horizon that would fit — then runs backward induction over the layers.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Hashable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from hybridsa.types import PlanResult


class ExactTooLarge(RuntimeError):
    """The reachable belief tree exceeds the entry budget (nothing was allocated past it)."""


class NotExplicit(ValueError):
    """The model is generative only (no ``predictive`` / ``expected_reward``): no exact solve exists."""


EXPLICIT_METHODS = ("predictive", "expected_reward")


def check_explicit(model) -> None:
    """Raise :class:`NotExplicit` naming the methods an exact solve needs and ``model`` lacks."""
    missing = [m for m in EXPLICIT_METHODS if not hasattr(model, m)]
    if missing:
        raise NotExplicit(
            f"the model {type(model).__name__} is generative (no {', '.join(missing)}): "
            f"the exact solver needs an explicit model"
        )


def belief_key(belief) -> Hashable:
    """The canonical key of a belief (its ``key()``), or its identity if it has none."""
    key = getattr(belief, "key", None)
    return key() if key is not None else ("id", id(belief))


@dataclass
class _Node:
    s: Hashable
    belief: Any
    # per legal action: (action, expected reward, [(prob, child index in next layer), ...])
    edges: list = field(default_factory=list)
    value: float = 0.0
    q: np.ndarray | None = None


class ExactSolver:
    """Bayes-optimal values by backward induction on the de-duplicated reachable belief tree.

    Args:
        model: an explicit model (see module docstring).
        s0: the observable start state.
        belief0: the start belief.
        horizon: number of decisions H; values are for H, H-1, ..., 1 steps to go.
        max_entries: refuse (ExactTooLarge) past this many (depth, s, belief) entries.
        discount: None uses ``model.discount``.
        policy: optional ``policy(s, belief, steps_to_go) -> action``: evaluate that fixed policy
            exactly instead of optimising (for "exact value >= any fixed policy" checks).

    Attributes:
        layers: ``layers[t]`` maps ``(s, key)`` to the node reached after t decisions.
        hits / lookups: de-duplication statistics of the expansion (``hit_rate``).
        seconds: wall time of the solve.
    """

    def __init__(
        self,
        model,
        s0,
        belief0,
        horizon: int,
        max_entries: int = 2_000_000,
        discount: float | None = None,
        policy: Callable | None = None,
    ):
        if horizon < 1:
            raise ValueError(f"horizon must be >= 1, got {horizon}")
        check_explicit(model)
        if getattr(belief0, "key", None) is None:
            raise NotExplicit(
                f"the belief {type(belief0).__name__} has no canonical key(): the exact solver needs an "
                "exact belief that has one (a particle belief is an approximation)"
            )
        self.model, self.horizon, self.max_entries = model, int(horizon), int(max_entries)
        self.discount = model.discount if discount is None else float(discount)
        self.policy = policy
        self.hits = self.lookups = 0
        t0 = time.perf_counter()
        self.layers: list[dict] = [{(s0, belief_key(belief0)): 0}]
        self.nodes: list[list[_Node]] = [[_Node(s0, belief0)]]
        self._expand()
        self._backward()
        self.seconds = time.perf_counter() - t0

    @property
    def hit_rate(self) -> float:
        return self.hits / self.lookups if self.lookups else 0.0

    @property
    def num_entries(self) -> int:
        return sum(len(layer) for layer in self.nodes)

    def _actions(self, node: _Node, steps_to_go: int):
        if self.policy is not None:
            return [self.policy(node.s, node.belief, steps_to_go)]
        return self.model.actions(node.s)

    def _expand(self) -> None:
        m, total = self.model, 1
        for t in range(self.horizon):
            index, nxt = {}, []
            for node in self.nodes[t]:
                if m.is_terminal(node.s):
                    continue
                for a in self._actions(node, self.horizon - t):
                    r = m.expected_reward(node.s, a, node.belief)
                    kids = []
                    for s2, o, p in m.predictive(node.s, a, node.belief):
                        b2 = node.belief.update(node.s, a, s2, o)
                        key = (s2, belief_key(b2))
                        self.lookups += 1
                        j = index.get(key)
                        if j is None:
                            j = index[key] = len(nxt)
                            nxt.append(_Node(s2, b2))
                            total += 1
                            if total > self.max_entries:
                                fits = t  # layers 0..t are complete: horizon t fits
                                raise ExactTooLarge(
                                    f"the reachable belief tree exceeds max_entries={self.max_entries} "
                                    f"at depth {t + 1} of horizon {self.horizon} "
                                    f"({sum(len(lay) for lay in self.nodes)} entries up to depth {t}); "
                                    f"horizon {fits} fits, or raise max_entries"
                                )
                        else:
                            self.hits += 1
                        kids.append((p, j))
                    node.edges.append((a, r, kids))
            self.layers.append(index)
            self.nodes.append(nxt)

    def _backward(self) -> None:
        gamma, A = self.discount, self.model.num_actions
        for t in range(self.horizon - 1, -1, -1):
            nxt = self.nodes[t + 1]
            for node in self.nodes[t]:
                q = np.full(A, -np.inf)
                for a, r, kids in node.edges:
                    q[a] = r + gamma * sum(p * nxt[j].value for p, j in kids)
                node.q = q
                node.value = float(q.max()) if node.edges else 0.0

    # ----- queries -----
    def node(self, s, belief, steps_to_go: int) -> _Node:
        """The entry for ``(s, belief)`` with ``steps_to_go`` decisions left.

        Raises:
            KeyError: if it is not reachable from the root in the model.
        """
        t = self.horizon - steps_to_go
        if not 0 <= t <= self.horizon:
            raise KeyError(f"steps_to_go={steps_to_go} outside 0..{self.horizon}")
        j = self.layers[t].get((s, belief_key(belief)))
        if j is None:
            raise KeyError(f"(s={s!r}, belief) with {steps_to_go} steps to go is not reachable from the root")
        return self.nodes[t][j]

    @property
    def value(self) -> float:
        """V* at the root."""
        return self.nodes[0][0].value

    def q_values(self, s, belief, steps_to_go: int) -> np.ndarray:
        """Shape (num_actions,): Q*; -inf for illegal actions."""
        return self.node(s, belief, steps_to_go).q

    def table(self):
        """Every entry as ``(depth, s, belief, value, q)`` — training targets for the learned layer."""
        for t, layer in enumerate(self.nodes[: self.horizon]):
            for node in layer:
                if node.q is not None and node.edges:
                    yield t, node.s, node.belief, node.value, node.q


class ExactPlanner:
    """The exact Bayes-optimal policy behind the Planner contract (``planner=exact``).

    The tree is solved once from the first ``plan`` call's (s, belief) and re-solved from the
    current node if the episode leaves it (e.g. a world that differs from the model).

    Args:
        model: an explicit model.
        horizon: decisions per episode.
        max_entries: forwarded to ExactSolver.
    """

    def __init__(self, model, horizon: int, max_entries: int = 2_000_000, seed: int = 0):
        self.model, self.horizon, self.max_entries = model, horizon, max_entries
        self.solver: ExactSolver | None = None
        self.steps_taken = 0

    def reset(self) -> None:
        self.steps_taken = 0  # the solved tree is kept: the next episode usually starts at its root

    def advance(self, a, o) -> None:
        self.steps_taken += 1

    def plan(self, s, belief, budget=None, steps_left: int | None = None) -> PlanResult:
        t0 = time.perf_counter()
        togo = steps_left if steps_left is not None else self.horizon - self.steps_taken
        try:
            if self.solver is None:
                raise KeyError
            node = self.solver.node(s, belief, togo)
        except KeyError:
            self.solver = ExactSolver(self.model, s, belief, togo, self.max_entries)
            node = self.solver.node(s, belief, togo)
        q = np.where(np.isfinite(node.q), node.q, np.nan)
        action = int(np.nanargmax(q))
        return PlanResult(
            action,
            q,
            np.zeros(self.model.num_actions, dtype=np.int64),
            0,
            time.perf_counter() - t0,
            node.value,
            {"entries": self.solver.num_entries},
        )
