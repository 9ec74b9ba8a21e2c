"""The one MCTS engine: POMCP, BAMCP and their guided variants are configurations of it.

Each simulation samples a hidden state ``x`` from the root belief (root sampling), descends a
tree keyed by the history of ``(a, o)`` with UCB1 or PUCT, expands one node, evaluates it with a
leaf evaluator (rollout, value table or network) and backs the discounted return up the path.

The tree is stored as parallel Python lists indexed by node id rather than one object per node:
list indexing is the cheapest access plain Python has (numpy scalar indexing is ~10x slower),
and re-rooting / compaction becomes a copy of a few lists.
"""

from __future__ import annotations

import math
import time
from collections.abc import Hashable
from dataclasses import dataclass

import numpy as np

from hybridsa.planners.evaluators import LeafEvaluator, RandomRollout
from hybridsa.types import Belief, Budget, ImpossibleObservation, PlanResult, make_rngs

_log, _sqrt, _inf = math.log, math.sqrt, math.inf


@dataclass
class MCTSSettings:
    """Settings of the engine (mirrored one-to-one by conf/planner/*.yaml).

    Attributes:
        simulations: default simulations per decision (when plan() gets no budget).
        seconds: default seconds per decision (None: simulations only).
        max_depth: steps per simulation (tree + rollout), relative to the current root.
        exploration: UCB1 / PUCT constant c.
        selection: "ucb1" (Q + c sqrt(ln N / n)) or "puct" (Q + c P sqrt(N) / (1 + n)).
        discount: None uses the model's discount.
        reuse_tree: keep the subtree of the real (a, o) between decisions.
        max_nodes: node cap; past it simulations evaluate at the frontier without expanding.
        root_chunk: root samples drawn from the belief at once (vectorised sampling).
        final: pick the final action by "q" (max value) or "visits" (most visited).
        seed: seed of the planner's random streams.
    """

    simulations: int | None = 1000
    seconds: float | None = None
    max_depth: int = 20
    exploration: float = 1.0
    selection: str = "ucb1"
    discount: float | None = None
    reuse_tree: bool = True
    max_nodes: int | None = None
    root_chunk: int = 256
    final: str = "q"
    seed: int = 0

    def __post_init__(self):
        if self.selection not in ("ucb1", "puct"):
            raise ValueError(f"selection must be 'ucb1' or 'puct', got {self.selection!r}")
        if self.final not in ("q", "visits"):
            raise ValueError(f"final must be 'q' or 'visits', got {self.final!r}")
        if self.max_depth < 1:
            raise ValueError(f"max_depth must be >= 1, got {self.max_depth}")
        if self.exploration < 0:
            raise ValueError(f"exploration must be >= 0, got {self.exploration}")


class MCTS:
    """Monte-Carlo tree search over histories with root sampling.

    Args:
        model: a :class:`hybridsa.types.Model`.
        settings: an :class:`MCTSSettings` (or keyword overrides of it).
        evaluator: a :class:`LeafEvaluator` (default: random rollout).
        prior: an object with ``probabilities(s, actions, belief, depth)`` for PUCT (default uniform).
    """

    def __init__(self, model, settings: MCTSSettings | None = None, evaluator: LeafEvaluator | None = None,
                 prior=None, **overrides):
        if settings is None:
            settings = MCTSSettings(**overrides)
        elif overrides:
            raise TypeError("pass either settings or keyword overrides, not both")
        self.model, self.settings = model, settings
        self.discount = model.discount if settings.discount is None else settings.discount
        self.np_rng, self.rng = make_rngs(settings.seed)
        self.evaluator = evaluator if evaluator is not None else RandomRollout()
        self.evaluator.bind(model, self.discount, self.np_rng)
        self.prior = prior
        if prior is None and settings.selection == "puct":
            from hybridsa.planners.evaluators import UniformPrior
            self.prior = UniformPrior()
        self._needs_belief = bool(getattr(self.evaluator, "needs_belief", False)
                                  or getattr(self.prior, "needs_belief", False))
        self.default_budget = (Budget(settings.simulations, settings.seconds)
                               if settings.simulations or settings.seconds else None)
        self.reset()

    # ----- tree storage -----
    def reset(self) -> None:
        """Drop the tree (the random streams continue)."""
        self._visits: list[int] = []
        self._acts: list[tuple] = []
        self._n: list[list[int]] = []
        self._q: list[list[float]] = []
        self._kids: list[list] = []
        self._prior: list = []
        self._state: list = []
        self._origin: list = []  # (parent, a, s2, o) for lazy node beliefs
        self._belief: list = []
        self._root: int | None = None
        # Node beliefs by (parent belief key, transition): nodes reached by different histories
        # with equal beliefs (counts in another order) share one update and one belief object.
        self._updates: dict = {}

    @property
    def num_nodes(self) -> int:
        return len(self._visits)

    def _new_node(self, s, parent=None, a=None, o=None, depth: int = 0, belief=None) -> int:
        """Append a node; ``belief`` is given for the root (children derive theirs lazily)."""
        acts = tuple(self.model.actions(s))
        k = len(acts)
        self._visits.append(0)
        self._acts.append(acts)
        self._n.append([0] * k)
        self._q.append([0.0] * k)
        self._kids.append([None] * k)
        self._state.append(s)
        self._origin.append((parent, a, s, o))
        self._belief.append(belief)
        node = len(self._visits) - 1
        if self.prior is not None:
            b = self._node_belief(node) if getattr(self.prior, "needs_belief", False) else None
            self._prior.append(list(self.prior.probabilities(s, acts, b, depth)))
        else:
            self._prior.append(None)
        return node

    def _node_belief(self, node: int):
        """The belief at a tree node: the root belief updated along the node's history (lazy)."""
        b = self._belief[node]
        if b is None:
            parent, a, s2, o = self._origin[node]
            pb = self._node_belief(parent)
            key_fn = getattr(pb, "key", None)
            memo = (key_fn(), self._state[parent], a, s2, o) if key_fn is not None else None
            b = self._updates.get(memo) if memo is not None else None
            if b is None:
                try:
                    b = pb.update(self._state[parent], a, s2, o)
                except ImpossibleObservation:
                    b = pb  # an approximate belief can miss a sampled outcome; keep the parent's
                if memo is not None:
                    self._updates[memo] = b
            self._belief[node] = b
        return b

    # ----- public API -----
    def plan(self, s: Hashable, belief: Belief, budget: Budget | float | None = None,
             max_depth: int | None = None) -> PlanResult:
        """Search from observable state ``s`` with hidden-state belief ``belief``.

        Args:
            budget: simulations (int), seconds (float) or a Budget; default from the settings.
            max_depth: decisions left, when the problem has a finite horizon: the search depth
                becomes ``min(settings.max_depth, max_depth)``.

        Returns:
            PlanResult with q_values and visits of shape (num_actions,).
        """
        budget = Budget.of(budget, self.default_budget)
        t0 = time.perf_counter()
        if self._root is None or not self.settings.reuse_tree or self._state[self._root] != s:
            self.reset()
            self._root = self._new_node(s, belief=belief)
        self._belief[self._root] = belief
        depth = self.settings.max_depth if max_depth is None else min(max_depth, self.settings.max_depth)
        sims = self._simulate(s, belief, budget, t0, depth)
        return self._result(sims, time.perf_counter() - t0)

    def advance(self, a: int, o: Hashable) -> None:
        """Re-root the tree on the real step ``(a, o)``, keeping that subtree (if reuse_tree)."""
        root = self._root
        if root is None or not self.settings.reuse_tree:
            self._root = None
            return
        try:
            i = self._acts[root].index(a)
        except ValueError:
            self._root = None
            return
        kd = self._kids[root][i]
        child = kd.get(o) if kd else None
        if child is None:
            self._root = None
        else:
            self._compact(child)

    def _compact(self, new_root: int) -> None:
        """Keep only the subtree of ``new_root``, renumbered from 0, so memory does not grow."""
        order, index = [new_root], {new_root: 0}
        for node in order:
            for kd in self._kids[node]:
                if kd:
                    for c in kd.values():
                        index[c] = len(order)
                        order.append(c)
        remap = lambda kd: None if kd is None else {o: index[c] for o, c in kd.items()}
        self._visits = [self._visits[i] for i in order]
        self._acts = [self._acts[i] for i in order]
        self._n = [self._n[i] for i in order]
        self._q = [self._q[i] for i in order]
        self._kids = [[remap(kd) for kd in self._kids[i]] for i in order]
        self._prior = [self._prior[i] for i in order]
        self._state = [self._state[i] for i in order]
        self._origin = [(index.get(p), a, s2, o) if p is not None else (None, a, s2, o)
                        for p, a, s2, o in (self._origin[i] for i in order)]
        self._origin[0] = (None, None, self._state[0], None)
        self._belief = [None] * len(order)
        self._root = 0

    # ----- the search -----
    def _simulate(self, s0, belief, budget: Budget, t0: float, max_depth: int) -> int:
        st = self.settings
        visits, acts_l, n_l, q_l, kids_l, prior_l = (self._visits, self._acts, self._n, self._q,
                                                     self._kids, self._prior)
        step, rng, np_rng = self.model.step, self.rng, self.np_rng
        evaluate, gamma, c = self.evaluator.evaluate, self.discount, st.exploration
        needs_b = getattr(self.evaluator, "needs_belief", False)
        puct = st.selection == "puct"
        cap = st.max_nodes if st.max_nodes is not None else _inf
        nsims = budget.simulations if budget.simulations is not None else 1 << 62
        deadline = t0 + budget.seconds if budget.seconds is not None else None
        root, chunk = self._root, st.root_chunk
        samples: list = []
        sims = 0
        path: list[tuple] = []  # (node, its counts list, its values list, child index, reward)
        while sims < nsims:
            if not samples:
                samples = belief.sample(np_rng, chunk)
                # Rows of an (n, N) array become lists of floats: scalar indexing of a list is
                # ~5x cheaper than of an ndarray row inside model.step.
                samples = samples.tolist() if isinstance(samples, np.ndarray) else list(samples)
                samples.reverse()
            x = samples.pop()
            s, node, depth, leaf = s0, root, 0, 0.0
            del path[:]
            while True:
                n = n_l[node]
                if puct:
                    q, p = q_l[node], prior_l[node]
                    sq = c * _sqrt(visits[node] + 1)
                    i, best = 0, -_inf
                    for j in range(len(n)):
                        v = q[j] + sq * p[j] / (1 + n[j])
                        if v > best:
                            i, best = j, v
                elif 0 in n:
                    i = n.index(0)
                else:
                    q, k2 = q_l[node], c * c * _log(visits[node])
                    i, best = 0, -_inf
                    for j in range(len(n)):
                        v = q[j] + _sqrt(k2 / n[j])
                        if v > best:
                            i, best = j, v
                s2, x2, r, done, o = step(s, x, acts_l[node][i], rng)
                path.append((node, n, q_l[node], i, r))
                depth += 1
                if done or depth >= max_depth:
                    break
                kd = kids_l[node][i]
                child = kd.get(o) if kd is not None else None
                if child is None:
                    if len(visits) < cap:
                        if kd is None:
                            kd = kids_l[node][i] = {}
                        child = kd[o] = self._new_node(s2, node, acts_l[node][i], o, depth)
                        if needs_b:
                            leaf = evaluate(s2, x2, max_depth - depth, rng, self._node_belief(child))
                            break
                    elif needs_b:
                        leaf = evaluate(s2, x2, max_depth - depth, rng, self._node_belief(node))
                        break
                    leaf = evaluate(s2, x2, max_depth - depth, rng)
                    break
                node, s, x = child, s2, x2
            g = leaf
            for nd, nn, qq, i, r in reversed(path):
                g = r + gamma * g
                visits[nd] += 1
                nn[i] += 1
                qq[i] += (g - qq[i]) / nn[i]
            sims += 1
            if deadline is not None and not sims & 15 and time.perf_counter() >= deadline:
                break
        return sims

    def _result(self, sims: int, seconds: float) -> PlanResult:
        root, A = self._root, self.model.num_actions
        q = np.full(A, np.nan)
        visits = np.zeros(A, dtype=np.int64)
        acts, n, qv = self._acts[root], self._n[root], self._q[root]
        for j, a in enumerate(acts):
            visits[a] = n[j]
            if n[j] > 0:
                q[a] = qv[j]
        if visits.sum() == 0:
            action = acts[0]
        elif self.settings.final == "visits":
            action = int(np.argmax(visits))
        else:
            action = int(np.nanargmax(q))
        value = float(np.nanmax(q)) if visits.sum() else float("nan")
        return PlanResult(action, q, visits, sims, seconds, value, {"tree_nodes": self.num_nodes})
