"""A θ-free leaf heuristic for stochastic-shortest-path HP²-MDPs: minus the steps to the goal.

Random rollouts on the seed's Ch.5 grids (Grid5, SeaGrid) almost never reach the goal within a
search horizon, so every leaf would read ``-depth_left`` and the tree would learn nothing from
them.  BAMCP (Guez et al. 2012) used a learned rollout policy instead; here every BAMCP variant
gets the same cheap, belief-independent heuristic, so the comparison between beliefs stays fair:

    V(s) = -cost * min(dist(s), depth_left)

where ``dist(s)`` is the breadth-first number of steps from ``s`` to a terminal state in the
*support graph* of the model (an edge s -> s2 whenever some action gives s2 positive probability
for some θ).  It is optimistic (a lower bound on the cost), exact for a deterministic world, and
truncated at the steps the simulation has left, like a rollout's return would be.
"""

from __future__ import annotations

from collections import deque

import numpy as np

from hybridsa.models.memo import per_model
from hybridsa.planners.search.evaluators import LeafEvaluator


def support_distances(model) -> np.ndarray:
    """Steps from every state to the nearest terminal state over possible transitions.

    Memoised per model (models are not mutated after construction): eval builds a planner, and
    so binds a GoalDistance, for every episode, and the scan of every row costs ~1 s on SeaGrid.

    Args:
        model: an :class:`~hybridsa.models.hppmdp.HPPMDP` (needs ``rows`` and ``terminal``).

    Returns:
        shape (S,) float array; ``inf`` where no terminal state is reachable.  Terminal states
        listed in ``model.info["failure_states"]`` are not targets (and stay ``inf``). Read-only.
    """
    return per_model(model, "support_distances", lambda: _support_distances(model))


def _support_distances(model) -> np.ndarray:
    preds: list[set[int]] = [set() for _ in range(model.num_states)]
    for (s, _a), row in model.rows.items():
        for s2, p in row.items():
            # A polynomial that is identically zero is no edge; any other can be positive somewhere.
            coeffs = (p.to_dense() if hasattr(p, "to_dense") else p).coeffs
            if np.any(coeffs != 0):
                preds[s2].add(s)
    dist = np.full(model.num_states, np.inf)
    # Failure states (e.g. SeaGrid shoals, issue #17) are terminal but are not goals: a leaf next
    # to a shoal must not look one step from home.  They keep dist = inf.
    failures = set(getattr(model, "info", {}).get("failure_states", ()))
    queue = deque(int(s) for s in np.flatnonzero(model.terminal) if int(s) not in failures)
    for s in queue:
        dist[s] = 0.0
    while queue:
        s2 = queue.popleft()
        for s in preds[s2]:
            if dist[s] == np.inf:
                dist[s] = dist[s2] + 1.0
                queue.append(s)
    dist.setflags(write=False)
    return dist


class GoalDistance(LeafEvaluator):
    """Leaf value ``-cost * min(dist(s), depth_left)`` (see the module docstring).

    Args:
        cost: the cost of one step (the model's reward is ``-cost``).
    """

    def __init__(self, cost: float = 1.0):
        self.cost = float(cost)

    def bind(self, model, discount, np_rng):
        super().bind(model, discount, np_rng)
        # A model without a transition table (e.g. a generative-only POMDP) can still be bound,
        # so that configs instantiate against any domain; evaluating on it is refused below.
        self._dist = support_distances(model).tolist() if hasattr(model, "rows") else None

    @property
    def distances(self) -> list | None:
        """Steps to the goal per state, length S (None before ``bind`` or for a model without rows)."""
        return getattr(self, "_dist", None)

    def evaluate(self, s, x, depth_left, rng):
        if self._dist is None:
            raise TypeError(
                f"GoalDistance needs an HP²-MDP-like model with `rows` and `terminal`, got {type(self.model).__name__}"
            )
        d = self._dist[s]
        return -self.cost * min(d, depth_left)

    def lower(self, lowered):
        """``-cost * min(dist[s], depth_left)`` in the kernel (GOAL); None without distances for ``lowered``."""
        if not self.evaluates_as(GoalDistance) or self.distances is None:
            return None
        from hybridsa.planners.search.compiled.evaluators import goal_twin  # numba: compiled use only

        return goal_twin(self.distances, self.cost, lowered)
