"""``CompiledMCTS``: the MCTS engine's compiled back end, with the Python engine's public API.

It runs the same search as :class:`hybridsa.planners.search.mcts.MCTS` (root sampling, UCB1 / PUCT
with a uniform prior, one expansion per simulation, the same leaf evaluators, the same node
cap and tree reuse) on a model lowered to arrays (``model.lower()``) with the loop in
:mod:`hybridsa.planners.search.compiled.kernel`.  :func:`can_compile` says whether a configuration
lowers; one that does not runs on the Python engine, which stays the reference.

Budgets.  The kernel has no clock, so the planner runs it in batches and checks
``time.perf_counter`` between them.  A simulation budget is one batch per chunk of root
samples; a time budget sizes each batch to about ``TIME_SLICE`` seconds from the rate measured
so far, so a decision overshoots its deadline by about one slice.

Randomness.  A belief with a mixture table (``lower_root``: the categorical, particle and polynomial beliefs) is
drawn from inside the kernel, one root sample per simulation (hybridsa/planners/search/compiled/root.py).  Other root
samples come from ``belief.sample(np_rng, n)`` on the planner's seeded numpy stream, as in the Python engine (or
``belief.sample_arrays``, the same draws as arrays, where the lowered model takes them: ``LoweredModel.sample_root``).
Each plan call draws one raw 64-bit number from that stream to seed the kernel's own stream (root draws,
outcomes, rollouts; hybridsa/planners/search/compiled/rng.py), whose state the planner owns.  A fixed seed and simulation
budget therefore give the same PlanResult in any process, and planners may interleave freely.
"""

from __future__ import annotations

import time
from collections.abc import Hashable

import numpy as np

from hybridsa.beliefs.mixture_table import MixtureTable
from hybridsa.models.memo import per_model
from hybridsa.planners.search.compiled.evaluators import lower_evaluator
from hybridsa.planners.search.compiled.kernel import simulate
from hybridsa.planners.search.compiled.rng import new_state
from hybridsa.planners.search.compiled.root import lower_root
from hybridsa.planners.search.compiled.tree import CompiledTree, root_summary
from hybridsa.planners.search.evaluators import RandomRollout
from hybridsa.planners.search.mcts import MCTSSettings, knowledge_counters, settings_of
from hybridsa.planners.search.plugins import check_plugins
from hybridsa.types import Belief, Budget, PlanResult, make_rngs

#: Target seconds per kernel batch under a time budget (the deadline overshoot is about this).
TIME_SLICE = 0.002
#: Root samples drawn per chunk under a simulation budget (fewer when fewer are left).
SIM_CHUNK = 4096
#: Initial tree capacity in nodes (it doubles as needed).
INITIAL_CAPACITY = 4096
_NO_CAP = np.int64(2**62)


def _next_batch(k: int, started: float, deadline: float, batch: int, rate: float) -> tuple[int, float]:
    """After a kernel call of ``k`` simulations begun at ``started``, under a time budget: ``(next batch, rate)``, the
    batch sized to about TIME_SLICE (or the time left) at the measured rate, 0 once the deadline has passed; the
    previous batch and rate when nothing ran."""
    now = time.perf_counter()
    if now >= deadline:
        return 0, rate
    if k:
        rate = k / max(now - started, 1e-7)
        batch = int(min(max(16, rate * min(TIME_SLICE, deadline - now)), 1 << 20))
    return batch, rate


def _lowered(model):
    """``model.lower()``, once per model object (None without ``lower``).  Why once: lowering walks every row in
    Python (~10 ms for the UAV); models are not mutated after construction, so the LoweredModel stays valid."""
    lower = getattr(model, "lower", None)
    if lower is None:
        return None
    return per_model(model, "lowered", lower)


#: ``model.lower()`` memoised per model object (None for a model without ``lower()``); guided search shares it.
lowered_of = _lowered


def can_compile(model, evaluator=None, prior=None, knowledge=None) -> bool:
    """Whether ``CompiledMCTS(model, evaluator=evaluator, prior=prior, knowledge=knowledge)`` would lower.

    True when the model has ``lower()``, the evaluator is None or declares a compiled twin for the model (its
    ``lower`` hook, hybridsa/planners/search/plugins.py), the prior is None or lowers to the kernel's uniform prior, and the
    knowledge is None or lowers (its ``rule``).
    Lowering the evaluator needs it bound; a copy is bound here so that the caller's object is untouched.
    """
    import copy

    if prior is not None and prior.lower() != "uniform":
        return False
    if knowledge is not None:
        try:
            knowledge.lower(knowledge.initial())
        except NotImplementedError:
            return False
    try:
        lowered = _lowered(model)
    except (ValueError, TypeError, KeyError, AttributeError):  # ModelError is a ValueError
        return False  # a model whose lowering fails cannot compile; the Python engine runs it
    if lowered is None:
        return False
    ev = RandomRollout() if evaluator is None else copy.copy(evaluator)
    try:
        ev.bind(model, lowered.discount, np.random.default_rng(0))
    except (ValueError, TypeError, KeyError, AttributeError):
        return False
    return lower_evaluator(ev, lowered) is not None


class CompiledMCTS:
    """Monte-Carlo tree search over histories with root sampling, compiled.

    Args:
        model: a model with ``lower()`` (TabularPOMDP, CompiledSOSAS, TabularMDP, HPPMDP).
        settings: an :class:`~hybridsa.planners.search.mcts.MCTSSettings` (or keyword overrides of it).
        evaluator: a LeafEvaluator that declares a compiled twin (its ``lower`` hook; default: random rollout).
        prior: None or a prior that lowers to the uniform one (UniformPrior: PUCT with a uniform prior).
        capacity: initial tree capacity in nodes (default INITIAL_CAPACITY, at most max_nodes);
            it only changes memory and speed, never results (the tree doubles when full).
        knowledge: None or a domain's legal and preferred actions
            (:class:`~hybridsa.models.knowledge.ActionKnowledge`, UCB1 only): POMCP's knowledge levels in the tree
            and in random rollouts (kernel.py).

    Raises:
        TypeError: a model without ``lower()``, an evaluator or prior without a compiled twin.
        ValueError: knowledge with a selection other than UCB1.
    """

    def __init__(
        self,
        model,
        settings: MCTSSettings | None = None,
        evaluator=None,
        prior=None,
        capacity: int | None = None,
        knowledge=None,
        **overrides,
    ):
        settings = settings_of(settings, overrides)
        self.model, self.settings = model, settings
        self.knowledge, self._counters = knowledge, knowledge_counters(knowledge, settings)  # the real history's
        if not hasattr(model, "lower"):
            raise TypeError(f"{type(model).__name__} has no lower(): it runs on the Python engine only")
        if prior is not None and prior.lower() != "uniform":
            raise TypeError(f"prior {type(prior).__name__} has no compiled twin (only the uniform prior lowers)")
        self.lowered = _lowered(model)
        self.discount = self.lowered.discount if settings.discount is None else float(settings.discount)
        self.np_rng, self.rng = make_rngs(settings.seed)
        self.evaluator = evaluator if evaluator is not None else RandomRollout()
        check_plugins(self.evaluator, prior)
        self.evaluator.bind(model, self.discount, self.np_rng)
        ev = lower_evaluator(self.evaluator, self.lowered)
        if ev is None:
            raise TypeError(
                f"evaluator {type(self.evaluator).__name__} has no compiled twin for {type(model).__name__}"
            )
        self.prior = prior
        self._ev = ev
        self._m = self.lowered.arrays()
        self._m_plain = tuple(self._m)  # the kernel's argument outside guided search (see _batch)
        self._rng = new_state(0)  # the kernel's stream, reseeded at each plan
        cap = settings.max_nodes
        if cap is not None and cap < 1:
            raise ValueError(f"max_nodes must be >= 1 (the root), got {cap}")
        capacity = INITIAL_CAPACITY if capacity is None else int(capacity)
        self.tree = CompiledTree(
            self.lowered.num_actions, self.lowered.num_observations, capacity if cap is None else min(capacity, cap)
        )
        self._max_nodes = _NO_CAP if cap is None else np.int64(cap)
        self._root_state: int | None = None

    @property
    def num_nodes(self) -> int:
        return self.tree.num_nodes if self._root_state is not None else 0

    def reset(self) -> None:
        """Drop the tree (the random streams continue), let the evaluator prepare an episode (its ``prepare``
        hook: what its first search would otherwise load), and start the knowledge's counters afresh."""
        if self.knowledge is not None:
            self._counters = list(self.knowledge.initial())
        self._drop_tree()

    def _drop_tree(self) -> None:
        """:meth:`reset` without the knowledge's counters (``advance`` drops a tree it cannot keep mid-episode)."""
        self._root_state = None
        self.tree.clear()
        self.evaluator.prepare(self.lowered, self.settings.max_depth)

    def plan(self, s: Hashable, belief: Belief, budget: Budget | float, steps_left: int | None = None) -> PlanResult:
        """Search from observable state ``s`` with hidden-state belief ``belief``.

        Args:
            budget: simulations (int), seconds (float) or a Budget.
            steps_left: decisions left, when the problem has a finite horizon: the search depth
                becomes ``min(settings.max_depth, steps_left)``.

        Returns:
            PlanResult with q_values and visits of shape (num_actions,); ``info["engine"]`` is
            "compiled".
        """
        if budget is None:
            raise ValueError("CompiledMCTS.plan needs a budget: simulations (int), seconds (float) or a Budget")
        budget = Budget.of(budget)
        t0 = time.perf_counter()
        L = self.lowered
        s_model, s = s, L.state_id(s)
        self._s_model = s_model
        if not 0 <= s < L.num_states:
            raise ValueError(f"state {s} is outside 0..{L.num_states - 1} of the lowered model")
        if self._root_state is None or not self.settings.reuse_tree or self._root_state != s:
            self.tree.new_root(s)
            self._root_state = s
            if self.knowledge is not None:
                self._prime_root(s)
        depth = self.settings.max_depth if steps_left is None else min(steps_left, self.settings.max_depth)
        if depth < 1:
            raise ValueError(f"the search depth must be >= 1, got {depth} (steps_left {steps_left})")
        self.evaluator.start_search(s_model, belief, depth, steps_left=steps_left)
        searched = self.evaluator.lower_search(self.lowered)  # a per-search table (hybridsa/planners/search/plugins.py)
        if searched is not None:
            self._ev = searched
        # The kernel's stream is reseeded from the planner's numpy stream at every plan (one raw 64-bit draw: the
        # same sequence in any process; Generator.integers cost 2.7 µs, random_raw 0.5 µs).
        self._rng[0] = self.np_rng.bit_generator.random_raw()
        sims = self._run(s, belief, budget, t0, depth)
        res = self._result(sims, time.perf_counter() - t0)
        res.info["sampling_seconds"] = self._sampling_seconds
        return res

    def _prime_root(self, s: int) -> None:
        """The knowledge's prior on a new root's slots (the kernel sets every other node's at its expansion)."""
        K, L, t = self.knowledge, self.lowered, self.tree
        if K.tree == 0:
            return
        lv = K.levels(self._s_model, self._counters)  # the Python rule (tested equal to the compiled one)
        for j in range(int(L.legal_count[s])):
            level = lv[int(L.legal[s, j])]
            if level == 0:
                t.edge_q[0, j] = -np.inf
            elif level == 2 and K.tree == 2:
                t.edge_n[0, j], t.edge_q[0, j] = K.prior_count, K.prior_value

    def _run(self, s: int, belief, budget: Budget, t0: float, depth: int) -> int:
        st = self.settings
        nsims = budget.simulations if budget.simulations is not None else 1 << 62
        deadline = t0 + budget.seconds if budget.seconds is not None else None
        puct = st.selection == "puct"
        c, gamma = float(st.exploration), float(self.discount)
        ts = time.perf_counter()
        table = lower_root(belief, self.lowered)
        if table is not None:  # the kernel draws each simulation's θ from the belief's mixture (root.py)
            self._sampling_seconds = time.perf_counter() - ts
            return self._run_drawn(s, table, nsims, deadline, depth, gamma, c, puct)
        return self._run_sampled(s, belief, nsims, deadline, depth, gamma, c, puct)

    def _run_drawn(self, s, table, nsims: int, deadline, depth: int, gamma: float, c: float, puct: bool) -> int:
        """Simulations with root samples drawn in the kernel: batches sized to the time slice, no sample arrays."""
        none_x, none_th = np.zeros(0, dtype=np.int64), np.zeros((0, self.lowered.theta_dim))
        sims, batch = 0, 64
        while sims < nsims:
            want = nsims - sims if deadline is None else min(nsims - sims, batch)
            tb = time.perf_counter()
            k = self._batch(s, none_x, none_th, want, depth, gamma, c, puct, table)
            sims += k
            if k < want:
                self.tree.grow()
            if deadline is not None:
                batch, _ = _next_batch(k, tb, deadline, batch, 0.0)
                if batch == 0:
                    break
        return sims

    def _run_sampled(self, s: int, belief, nsims: int, deadline, depth: int, gamma: float, c: float, puct: bool):
        """Simulations on root samples drawn in Python (``LoweredModel.sample_root``), in chunks."""
        st, tree = self.settings, self.tree
        xs = th = None
        pos, sims = 0, 0
        self._sampling_seconds = 0.0
        batch = 64  # first batch under a time budget; then sized from the measured rate
        rate = 0.0  # simulations per second of the last batch
        sample_cost = 0.0  # seconds per root sample (drawn and encoded), from the last chunk
        while sims < nsims:
            if xs is None or pos >= len(xs):
                if deadline is None:
                    chunk = min(nsims - sims, max(SIM_CHUNK, st.root_chunk))
                else:
                    # Enough samples for the time left at the measured rate (one belief.sample call
                    # costs tens of µs, as much as ~100 compiled simulations), within
                    # [root_chunk, SIM_CHUNK], and no more than one time slice of drawing (a
                    # belief without sample_arrays may build a Python object per sample).
                    left = rate * max(deadline - time.perf_counter(), 0.0)
                    chunk = min(max(left, st.root_chunk), SIM_CHUNK)
                    if sample_cost > 0.0:
                        chunk = min(chunk, max(st.root_chunk, TIME_SLICE / sample_cost))
                    chunk = min(nsims - sims, int(chunk))
                ts = time.perf_counter()
                xs, th = self.lowered.sample_root(belief, self.np_rng, chunk)
                drawn = time.perf_counter() - ts
                self._sampling_seconds += drawn
                sample_cost = drawn / chunk
                pos = 0
            want = min(nsims - sims, len(xs) - pos)
            if deadline is not None:
                want = min(want, batch)
            tb = time.perf_counter()
            k = self._batch(s, xs[pos:], th[pos:], want, depth, gamma, c, puct)
            pos += k
            sims += k
            if k < want:
                tree.grow()  # the kernel stops early only when the tree is full and may grow
            if deadline is not None:
                batch, rate = _next_batch(k, tb, deadline, batch, rate)
                if batch == 0:
                    break
        return sims

    def _batch(
        self,
        s: int,
        xs: np.ndarray,
        th: np.ndarray,
        want: int,
        depth: int,
        gamma: float,
        c: float,
        puct: bool,
        table: MixtureTable | None = None,
    ) -> int:
        """One kernel call: up to ``want`` simulations on root samples ``xs``, ``th`` (or drawn from ``table``);
        returns how many ran."""
        bonus, guide = self._kernel_extras()
        know = None
        if self.knowledge is not None:  # the root's counters are the real history's (hybridsa/models/knowledge.py)
            know = tuple(self.knowledge.lower(self._counters))
        if guide is None:
            # Plain tuples: numba's dispatch types a NamedTuple argument field by field in Python, ~2.5x the time of a
            # plain tuple (measured: ~12 µs against ~5 µs for these three, most of a 1-simulation decision).  The
            # kernel unpacks them by position; guided search's helpers read the model's fields by name.
            m, t, ev = self._m_plain, self.tree.plain_arrays(), tuple(self._ev)
            table = None if table is None else tuple(table)
        else:
            m, t, ev = self._m, self.tree.arrays(), self._ev
        return simulate(
            m,
            t,
            ev,
            bonus,
            guide,
            table,
            know,
            s,
            xs,
            th,
            want,
            depth,
            gamma,
            c,
            puct,
            self._max_nodes,
            self._rng,
        )

    def _kernel_extras(self) -> tuple:
        """``(bonus, guide)`` of the next kernel call: None, None here; a bid search's RowBonus (bid.py) and guided
        search's LoweredGuide (guided.py) replace them (kernel.py: numba drops the code of a None argument)."""
        return None, None

    def advance(self, a: int, o: Hashable) -> None:
        """Re-root the tree on the real step ``(a, o)``, keeping that subtree (if reuse_tree); the knowledge's
        counters take the step."""
        if self.knowledge is not None:
            self.knowledge.step(self._counters, a, o)
        root_s = self._root_state
        if root_s is None or not self.settings.reuse_tree:
            self._drop_tree()
            return
        L = self.lowered
        legal = L.legal[root_s, : L.legal_count[root_s]].tolist()
        try:
            o = L.state_id(o)
        except ValueError:  # not an observation of the lowered model: start afresh
            self._drop_tree()
            return
        if a not in legal or not 0 <= o < L.num_observations:
            self._drop_tree()
            return
        child = self.tree.child(0, legal.index(a), o)
        if child < 0:
            self._drop_tree()
            return
        self.tree.reroot(child)
        self._root_state = int(self.tree.node_state[0])

    def _result(self, sims: int, seconds: float) -> PlanResult:
        L, tree = self.lowered, self.tree
        s = self._root_state
        # One compiled call: the dozen small numpy calls it replaces took ~60 µs of a cold decision.
        action, value, q, visits = root_summary(
            tree.edge_n[0],
            tree.edge_q[0],
            L.legal[s],
            int(L.legal_count[s]),
            L.num_actions,
            self.settings.final == "visits",
        )
        return PlanResult(
            int(action), q, visits, sims, seconds, float(value), {"tree_nodes": tree.num_nodes, "engine": "compiled"}
        )
