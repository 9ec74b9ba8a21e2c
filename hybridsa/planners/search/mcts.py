"""The one MCTS engine: POMCP, BAMCP and their guided variants are configurations of it.

Each simulation samples a hidden state ``x`` from the root belief (root sampling), descends a
tree keyed by the history of ``(a, o)`` with a selection function (UCB1 or PUCT,
:mod:`hybridsa.planners.search.selection`), expands one node, evaluates it with a leaf evaluator
(rollout, value table or network) and backs the discounted return up the path. The tree is a
struct of arrays (:mod:`hybridsa.planners.search.tree`).

Plug-ins (the evaluator and the prior) may define ``start_search(s, belief, depth, steps_left)``,
called at the start of every ``plan``, and ``search_info() -> dict``, merged into the
``PlanResult.info``; guided search uses them to know the root's steps to go and to report its
network calls, so it is the engine composed with a network prior and value, not a subclass.
"""

from __future__ import annotations

import time
from collections.abc import Hashable
from dataclasses import dataclass, field

import numpy as np

from hybridsa.planners.search.evaluators import LeafEvaluator, RandomRollout, UniformPrior
from hybridsa.planners.search.plugins import check_knowledge, check_plugins
from hybridsa.planners.search.selection import SELECTIONS, ucb1_knowledge
from hybridsa.planners.search.tree import Tree
from hybridsa.types import Belief, Budget, ImpossibleObservation, PlanResult, make_rngs

_inf = float("inf")


@dataclass
class MCTSSettings:
    """Settings of the engine (mirrored one-to-one by conf/planner/*.yaml).

    The budget is not a setting: every ``plan`` call gets one (``planner.budget`` in the configs).

    Attributes:
        max_depth: search depth: steps per simulation (tree + rollout), relative to the current root.
        exploration: UCB1 / PUCT constant c.
        selection: "ucb1" (Q + c sqrt(ln N / n)) or "puct" (Q + c P sqrt(N) / (1 + n)).
        discount: None uses the model's discount.
        reuse_tree: keep the subtree of the real (a, o) between decisions.
        max_nodes: node cap; past it simulations evaluate at the frontier without expanding.
        root_chunk: root samples drawn from the belief at once (vectorised sampling).
        final: pick the final action by "q" (max value) or "visits" (most visited).
        seed: seed of the planner's random streams.
    """

    # metadata: range rules checked when a config is composed (hybridsa.runs.validate)
    max_depth: int = field(default=20, metadata={"ge": 1})
    exploration: float = field(default=1.0, metadata={"ge": 0})
    selection: str = field(default="ucb1", metadata={"choices": tuple(SELECTIONS)})
    discount: float | None = field(default=None, metadata={"gt": 0, "le": 1})
    reuse_tree: bool = True
    max_nodes: int | None = field(default=None, metadata={"ge": 1})
    root_chunk: int = field(default=256, metadata={"ge": 1})
    final: str = field(default="q", metadata={"choices": ("q", "visits")})
    seed: int = 0

    def __post_init__(self):
        if self.selection not in SELECTIONS:
            raise ValueError(f"selection must be one of {sorted(SELECTIONS)}, got {self.selection!r}")
        if self.final not in ("q", "visits"):
            raise ValueError(f"final must be 'q' or 'visits', got {self.final!r}")
        if self.max_depth < 1:
            raise ValueError(f"max_depth must be >= 1, got {self.max_depth}")
        if self.exploration < 0:
            raise ValueError(f"exploration must be >= 0, got {self.exploration}")
        if self.root_chunk < 1:
            raise ValueError(f"root_chunk must be >= 1, got {self.root_chunk}")
        if self.max_nodes is not None and self.max_nodes < 1:
            raise ValueError(f"max_nodes must be >= 1 or None, got {self.max_nodes}")


def settings_of(settings: MCTSSettings | None, overrides: dict) -> MCTSSettings:
    """The engines' settings: ``settings``, or an MCTSSettings of the keyword ``overrides`` (not both)."""
    if settings is None:
        return MCTSSettings(**overrides)
    if overrides:
        raise TypeError("pass either settings or keyword overrides, not both")
    return settings


def knowledge_counters(knowledge, settings: MCTSSettings) -> list | None:
    """The real history's knowledge counters at the start of an episode (None without knowledge), after
    :func:`~hybridsa.planners.search.plugins.check_knowledge` has accepted the knowledge for these settings."""
    check_knowledge(knowledge, settings)
    return None if knowledge is None else list(knowledge.initial())


class MCTS:
    """Monte-Carlo tree search over histories with root sampling.

    Args:
        model: a :class:`hybridsa.types.Model`.
        settings: an :class:`MCTSSettings` (or keyword overrides of it).
        evaluator: a :class:`~hybridsa.planners.search.plugins.LeafEvaluator` (default: random rollout).
        prior: an :class:`~hybridsa.planners.search.plugins.ActionPrior` for PUCT (default uniform); the hooks of both
            are documented in hybridsa/planners/search/plugins.py.
        knowledge: None or a domain's legal and preferred actions (:class:`~hybridsa.models.knowledge.ActionKnowledge`,
            UCB1 only): at each new node illegal actions are never selected and preferred ones start at the prior
            count and value; selection is POMCP's UCB (:func:`~hybridsa.planners.search.selection.ucb1_knowledge`); a random
            rollout draws from the preferred actions, else the legal ones (the compiled kernel's twin).
    """

    def __init__(
        self,
        model,
        settings: MCTSSettings | None = None,
        evaluator: LeafEvaluator | None = None,
        prior=None,
        knowledge=None,
        **overrides,
    ):
        settings = settings_of(settings, overrides)
        self.model, self.settings = model, settings
        self.knowledge, self._counters = knowledge, knowledge_counters(knowledge, settings)
        self.discount = model.discount if settings.discount is None else settings.discount
        self.np_rng, self.rng = make_rngs(settings.seed)
        self.evaluator = evaluator if evaluator is not None else RandomRollout()
        check_plugins(self.evaluator, prior)
        self.evaluator.bind(model, self.discount, self.np_rng)
        self.prior = prior
        if prior is None and settings.selection == "puct":
            self.prior = UniformPrior()
        self.select = SELECTIONS[settings.selection] if knowledge is None else ucb1_knowledge
        # the knowledge's rollout replaces a random one only (as in the kernel: RANDOM rollouts)
        self._know_rollout = (
            knowledge is not None and knowledge.rollout > 0 and self.evaluator.evaluates_as(RandomRollout)
        )
        self.tree = Tree()
        self._drop_tree()  # not reset(): the evaluator's prepare hook may load a checkpoint, which waits for use

    def reset(self) -> None:
        """Drop the tree (the random streams continue), let the evaluator prepare an episode (its
        ``prepare(lowered=None, max_depth)`` hook: what its first search would otherwise load), and start the
        knowledge's counters afresh."""
        if self.knowledge is not None:
            self._counters = list(self.knowledge.initial())
        self._new_search()

    def _new_search(self) -> None:
        """:meth:`reset` without the knowledge's counters (a plan that cannot keep the tree, mid-episode)."""
        self._drop_tree()
        self.evaluator.prepare(None, self.settings.max_depth)

    def _drop_tree(self) -> None:
        self.tree.clear()
        # Node beliefs by (parent belief key, transition): nodes reached by different histories
        # with equal beliefs (counts in another order) share one update and one belief object.
        self._updates: dict = {}

    @property
    def num_nodes(self) -> int:
        return len(self.tree)

    def _new_node(self, s, parent=None, a=None, o=None, depth: int = 0, belief=None, counters=None) -> int:
        """Append a node; ``belief`` is given for the root (children derive theirs lazily); ``counters`` are the
        knowledge's after the node's history (its slots' prior)."""
        acts = tuple(self.model.actions(s))
        node = self.tree.add(s, acts, (parent, a, s, o), belief)
        K = self.knowledge
        if K is not None and K.tree > 0:
            lv = K.levels(s, counters)
            n, q = self.tree.child_n[node], self.tree.child_q[node]
            for j, b in enumerate(acts):
                if lv[b] == 0:
                    q[j] = -_inf  # never selected (ucb1_knowledge skips it)
                elif lv[b] == 2 and K.tree == 2:
                    n[j], q[j] = K.prior_count, K.prior_value
        if self.prior is not None:
            b = self._node_belief(node) if self.prior.needs_belief else None
            self.tree.prior[node] = list(self.prior.probabilities(s, acts, b, depth))
        return node

    def _node_belief(self, node: int):
        """The belief at a tree node: the root belief updated along the node's history (lazy)."""
        tree = self.tree
        b = tree.belief[node]
        if b is None:
            parent, a, s2, o = tree.origin[node]
            pb = self._node_belief(parent)
            key_fn = getattr(pb, "key", None)
            memo = (key_fn(), tree.state[parent], a, s2, o) if key_fn is not None else None
            b = self._updates.get(memo) if memo is not None else None
            if b is None:
                try:
                    b = pb.update(tree.state[parent], a, s2, o)
                except ImpossibleObservation:
                    b = pb  # an approximate belief can miss a sampled outcome; keep the parent's
                if memo is not None:
                    self._updates[memo] = b
            tree.belief[node] = b
        return b

    # ----- public API -----
    def plan(self, s: Hashable, belief: Belief, budget: Budget | float, steps_left: int | None = None) -> PlanResult:
        """Search from observable state ``s`` with hidden-state belief ``belief``.

        Args:
            budget: simulations (int), seconds (float) or a Budget.
            steps_left: decisions left in the episode, when the problem has a finite horizon: the
                search depth becomes ``min(settings.max_depth, steps_left)``.

        Returns:
            PlanResult with q_values and visits of shape (num_actions,).
        """
        if budget is None:
            raise ValueError("MCTS.plan needs a budget: simulations (int), seconds (float) or a Budget")
        budget = Budget.of(budget)
        t0 = time.perf_counter()
        depth = self.settings.max_depth if steps_left is None else min(steps_left, self.settings.max_depth)
        plugins = (self.evaluator,) if self.prior is None else (self.evaluator, self.prior)
        for plug in plugins:  # before the root is made: the prior is asked about it
            plug.start_search(s, belief, depth, steps_left=steps_left)
        tree = self.tree
        if tree.root is None or not self.settings.reuse_tree or tree.state[tree.root] != s:
            self._new_search()
            tree.root = self._new_node(s, belief=belief, counters=self._counters)
        tree.belief[tree.root] = belief
        sims = self._simulate(s, belief, budget, t0, depth)
        res = self._result(sims, time.perf_counter() - t0)
        for plug in plugins:
            res.info.update(plug.search_info())
        return res

    def advance(self, a: int, o: Hashable) -> None:
        """Re-root the tree on the real step ``(a, o)``, keeping that subtree (if reuse_tree); the knowledge's
        counters take the step."""
        if self.knowledge is not None:
            self.knowledge.step(self._counters, a, o)
        tree = self.tree
        if tree.root is None or not self.settings.reuse_tree:
            tree.root = None
            return
        child = tree.child(tree.root, a, o)
        if child is None:
            tree.root = None
        else:
            tree.keep_subtree(child)

    # ----- the search -----
    def _simulate(self, s0, belief, budget: Budget, t0: float, max_depth: int) -> int:
        st, tree = self.settings, self.tree
        visits, acts_l, n_l, q_l, kids_l, prior_l = (
            tree.visits,
            tree.actions,
            tree.child_n,
            tree.child_q,
            tree.children,
            tree.prior,
        )
        step, rng, np_rng, select = self.model.step, self.rng, self.np_rng, self.select
        evaluate, gamma, cexp = self.evaluator.evaluate, self.discount, st.exploration
        know_roll = self._know_rollout
        if know_roll:
            evaluate = self._rollout_with(self.knowledge)
        needs_b = self.evaluator.needs_belief
        cap = st.max_nodes if st.max_nodes is not None else _inf
        nsims = budget.simulations if budget.simulations is not None else 1 << 62
        deadline = t0 + budget.seconds if budget.seconds is not None else None
        root, chunk = tree.root, st.root_chunk
        know = self.knowledge
        know_step = know.step if know is not None else None
        c = None  # this simulation's knowledge counters
        samples: list = []
        sims, sampling = 0, 0.0
        path: list[tuple] = []  # (node, its counts list, its values list, child index, reward)
        while sims < nsims:
            if not samples:
                ts = time.perf_counter()
                samples = belief.sample(np_rng, chunk)
                # Rows of an (n, N) array become lists of floats: scalar indexing of a list is
                # ~5x cheaper than of an ndarray row inside model.step.
                samples = samples.tolist() if isinstance(samples, np.ndarray) else list(samples)
                samples.reverse()
                sampling += time.perf_counter() - ts
            x = samples.pop()
            s, node, depth, leaf = s0, root, 0, 0.0
            if know is not None:
                c = list(self._counters)
            del path[:]
            while True:
                n = n_l[node]
                i = select(n, q_l[node], visits[node], prior_l[node], cexp)
                a = acts_l[node][i]
                s2, x2, r, done, o = step(s, x, a, rng)
                if know is not None:
                    know_step(c, a, o)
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
                        child = kd[o] = self._new_node(s2, node, a, o, depth, counters=c)
                        if needs_b:
                            leaf = evaluate(s2, x2, max_depth - depth, rng, self._node_belief(child))
                            break
                    elif needs_b:
                        leaf = evaluate(s2, x2, max_depth - depth, rng, self._node_belief(node))
                        break
                    if know_roll:
                        leaf = evaluate(s2, x2, max_depth - depth, rng, c)
                    else:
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
        self._sampling_seconds = sampling
        return sims

    def _rollout_with(self, know):
        """The knowledge's random rollout ``f(s, x, depth_left, rng, counters)``: uniform over its rollout actions
        (preferred, else legal) for ``depth_left`` steps, updating ``counters`` (the kernel's RANDOM twin)."""
        step, gamma, actions, pick, update = (
            self.model.step,
            self.discount,
            self.model.actions,
            know.rollout_actions,
            know.step,
        )

        def rollout(s, x, depth_left, rng, counters):
            ret, disc = 0.0, 1.0
            for _ in range(depth_left):
                acts = pick(s, counters)
                if not acts:
                    acts = actions(s)
                a = acts[int(rng.random() * len(acts))]
                s, x, r, done, o = step(s, x, a, rng)
                ret += disc * r
                if done:
                    break
                update(counters, a, o)
                disc *= gamma
            return ret

        return rollout

    def _result(self, sims: int, seconds: float) -> PlanResult:
        tree = self.tree
        root, A = tree.root, self.model.num_actions
        q = np.full(A, np.nan)
        visits = np.zeros(A, dtype=np.int64)
        acts, n, qv = tree.actions[root], tree.child_n[root], tree.child_q[root]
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
        return PlanResult(
            action,
            q,
            visits,
            sims,
            seconds,
            value,
            {"tree_nodes": self.num_nodes, "engine": "python", "sampling_seconds": self._sampling_seconds},
        )
