"""The frozen-belief network leaf: the value head at the *root's* belief, tabulated per search.

Guided search proper (hybridsa/learn/guided.py) asks the net about every new node's own belief,
so every expansion pays a belief update and a feature projection.  For categorical beliefs the
compiled kernel does both (hybridsa/planners/search/compiled/guided.py); for the other families (Bernstein
coefficients, particle statistics, Dirichlet counts) those updates are Python, and they, not the
net, bound the search at about 10³ simulations per second (Grid5: 800/s).

:class:`RootNetValue` keeps the search compiled for every family by freezing the belief at the
root: the leaf value of a node with observable state ``s`` and ``k`` steps of search left is
``V_net(s, b_root, togo(k))``, ``togo(k) = k + steps_left - depth``: the steps left in the episode after the
node, when the engine passes the episode's ``steps_left`` (the search depth may stop short of the episode's end;
``Guide.start_search``).  Before each search it evaluates the value head once for every
observable state and every ``k`` up to the search depth, one batched forward of ``S·(depth+1)``
rows, and hands the table ``(S, depth + 1)`` to the compiled kernel (evaluator kind
``VALUE_TOGO``, hybridsa/planners/search/compiled/evaluators.py).  What the belief learns inside the tree
still reaches the value through the root-sampled θ of each simulation (BAMCP); what is lost is
the net's view of the posterior *at* the leaf, which within one search's few steps of depth moves
little from the root's.  docs/learned/hundredth_beliefs.md measures what it buys (500 paired
episodes per domain against pure search at 1x and 100x the simulations).

The same evaluator runs on the Python engine (``evaluate`` reads the same function at the node's
state), which is the reference the compiled table is tested against.
"""

from __future__ import annotations

import numpy as np

from hybridsa.beliefs.particles import ParticleBelief, quantile_levels
from hybridsa.learn.guide import Guide
from hybridsa.models.memo import per_model
from hybridsa.planners.search.plugins import ActionPrior, LeafEvaluator


class RootNetValue(LeafEvaluator):
    """Leaf value ``V_net(s, b_root, togo(depth_left))`` (module docstring: the episode's steps left after the node).

    Args:
        guide: the :class:`Guide` with the net and its feature encoder (it may load lazily).
        prior: also give the compiled kernel a PUCT prior: the policy head at the root's belief, per
            (state, steps left), tabulated like the value (:meth:`compiled_prior`); False: uniform.
        prior_mix: share of uniform mass mixed into that prior.

    Attributes:
        root_belief: the belief of the search in progress (set by :meth:`start_search`).
    """

    needs_belief = False  # the node's own belief is not needed: that is the point

    def __init__(self, guide: Guide, prior: bool = False, prior_mix: float = 0.0):
        if not 0.0 <= prior_mix <= 1.0:
            raise ValueError(f"prior mix must lie in [0, 1], got {prior_mix}")
        self.guide, self.prior, self.prior_mix = guide, bool(prior), float(prior_mix)
        self._prior_table = None  # (S, depth + 1, A) prior of the last table, for compiled_prior
        self.root_belief = None
        self._depth = 0
        self._root_state = None
        self.tables = 0  # tables built (one per search)
        self._value_buf, self._prior_buf = _TableBuffer(), _TableBuffer()
        self._lazy = None  # (lowered, net, LazyNetTable) of the last search (_table)
        self._lowered_lazy = (None, None)  # (LazyNetTable, its LoweredEvaluator): lower_search's last

    def prepare(self, lowered, max_depth: int) -> None:
        """Engine hook at ``reset`` (before an episode): load the net and, for the compiled engine (``lowered`` not
        None), take its lazy table, so that the first decision's time is its search's alone, as a pure search's is
        (its lowering and tree are made with the planner).  Raises CheckpointError as the first search would."""
        self.guide.ensure()
        if lowered is not None:
            self._table(lowered, int(max_depth))

    def _table(self, lowered, depth: int):
        """The lazy table for ``lowered`` and this net with more than ``depth`` columns: this evaluator's last one
        while it fits (a dict lookup and key build per decision cost more than the rest of lazy_table)."""
        net, got = self.guide.net, self._lazy
        if got is None or got[0] is not lowered or got[1] is not net or got[2].shape[1] <= depth:
            got = self._lazy = (
                lowered,
                net,
                _lazy_table(self.model, lowered, self.guide.encoder, net, self.prior, self.prior_mix, depth + 1),
            )
        return got[2]

    def start_search(self, s, belief, depth: int, steps_left: int | None = None) -> None:
        """Engine hook: load the net if needed and freeze ``belief`` (and the root ``s``) for this search; a leaf
        ``k`` search steps from the end is asked with ``k + steps_left - depth`` steps to go (Guide.start_search)."""
        self.guide.ensure()
        self.guide.start_search(depth, steps_left)
        self.root_belief, self._depth, self._root_state = belief, int(depth), s

    def search_info(self) -> dict:
        return {"net_tables": self.tables}

    def evaluate(self, s, x, depth_left, rng, belief=None):
        if depth_left <= 0:
            return 0.0
        if self.root_belief is None:
            raise ValueError("RootNetValue.evaluate before start_search: the engine calls the hook at each plan")
        return self.guide.outputs(s, self.root_belief, self.guide.togo(int(depth_left)))[0]

    def compiled_values(self, lowered) -> np.ndarray:
        """The table for the compiled kernel, shape ``(S, depth + 1)``: ``[s, k] = V_net(s, b_root, k)``, 0 at k = 0.

        Only the entries a search can read are computed: ``(s, depth - d)`` for the states ``s``
        reachable from the root in exactly ``d`` steps (:func:`reachable_layers`); the rest are NaN.
        On a large joint model (seq_3x10: 10,648 states) the full table was a forward pass of 117k
        rows, 1.1 s per decision; the reachable entries are a fraction of it.  Before the first
        search (when the planner lowers its evaluator at construction) the table is ``(S, 1)`` of
        NaN: a search that read it would return NaN values, never plausible ones.  With ``prior``
        the same forward pass fills the table :meth:`compiled_prior` returns.

        Raises:
            TypeError: a lowered model whose ids are not its states (a state_encoder) and that has no
                state_decoder to get them back, since the encoder needs the model's own states.
        """
        from hybridsa.planners.search.compiled.net import frozen_belief_tables  # numba: compiled use only

        S = lowered.num_states
        self._prior_table = None
        if self.root_belief is None:
            return np.full((S, 1), np.nan)
        enc, depth, net = self.guide.encoder, self._depth, self.guide.net
        rows_s, rows_k, base, low = self._rows(lowered, enc, net)
        table = self._value_buf.take((S, depth + 1), np.nan, rows_s, rows_k)
        table[:, 0] = 0.0
        prior = (
            self._prior_buf.take((S, depth + 1, lowered.num_actions), 0.0, rows_s, rows_k) if self.prior else _NO_PRIOR
        )
        if len(rows_s):
            # The first layer's pre-activation is [state | belief | togo] @ W1 + b1; the state and togo parts
            # are fixed per (root, depth) and cached in ``base``, the belief part is one row per search.
            sf, B = enc.state_size, enc.belief_size
            first = base + enc.belief_part(self.root_belief) @ net.W[0][sf : sf + B]
            frozen_belief_tables(
                first,
                low.Wm,
                low.B,
                low.Wh,
                low.bh,
                low.relu,
                low.loc,
                low.scale,
                rows_s,
                rows_k,
                lowered.legal,
                lowered.legal_count,
                self.prior_mix,
                table,
                prior,
                self.prior,
            )
        self._prior_table = prior if self.prior else None
        self.tables += 1
        return table

    def compiled_prior(self, lowered) -> np.ndarray | None:
        """The PUCT prior of the last :meth:`compiled_values` table, shape ``(S, depth + 1, A)`` by legal slot.

        ``[s, k, j]`` is the policy head's masked softmax at ``(s, b_root, k)`` over the legal actions
        of ``s`` (slot j = ``lowered.legal[s, j]``), mixed with ``prior_mix`` uniform; entries no search
        reads are 0.  None when this evaluator has no prior (or before the first search).
        """
        return self._prior_table if self.prior and self.root_belief is not None else None

    def lower(self, lowered):
        """Engine hook, at construction: before any search the twin is an ``(S, 1)`` table of NaN (VALUE_TOGO; a
        search never reads it, :meth:`lower_search` replaces it at every ``plan``)."""
        from hybridsa.planners.search.compiled.evaluators import togo_twin  # numba: compiled use only

        return togo_twin(self.compiled_values(lowered), lowered)

    def lower_search(self, lowered):
        """Engine hook, at each ``plan`` after :meth:`start_search`: the lazy table of this search (NET_TOGO).

        The LoweredEvaluator of the last table is kept while the table is the same object: the table updates its
        arrays in place, and lowering it anew cost ~8 µs of a ~0.2 ms guided decision.
        """
        from hybridsa.planners.search.compiled.evaluators import lower_net_table

        lazy = self.lazy_table(lowered)
        if lazy is None:
            return None
        if self._lowered_lazy[0] is not lazy:
            self._lowered_lazy = (lazy, lower_net_table(lazy))
        return self._lowered_lazy[1]

    def lower_eager(self, lowered):
        """The eager twin of this search: every reachable entry computed up front (:meth:`compiled_values` and
        :meth:`compiled_prior`, VALUE_TOGO); tests compare it with the lazy one of :meth:`lower_search`."""
        from hybridsa.planners.search.compiled.evaluators import togo_twin

        return togo_twin(self.compiled_values(lowered), lowered, self.compiled_prior(lowered))

    def lazy_table(self, lowered):
        """The lazy table the compiled kernel fills as it reads it (kind NET_TOGO), or None before the first search.

        Returns:
            a :class:`~hybridsa.planners.search.compiled.net.LazyNetTable` of shape ``(S, K)``, K > the search depth,
            with nothing computed yet: entry ``(s, k)`` becomes ``V_net(s, b_root, k)`` (and the prior with it)
            when the search first reads it.  The same values as :meth:`compiled_values`'s eager table, to
            rounding (tests/learn/test_root_leaf.py): the eager table computes every reachable entry, hundreds,
            where a search of a hundred simulations reads a few dozen.  It is shared by every planner of this
            net, problem and prior in the process (one search runs at a time), so a planner built per episode
            allocates nothing.
        """
        if self.root_belief is None:
            return None
        enc, net = self.guide.encoder, self.guide.net
        lazy = self._table(lowered, self._depth)
        # Which steps-to-go inputs KW holds: k plus the steps the episode goes on past the search (finite horizon:
        # Guide.start_search), or the root's for every k (Guide.togo).
        togo_key = (
            ("k", self.guide.togo_offset)
            if self.guide.meta.get("finite_horizon", True)
            else ("root", self.guide.togo(1))
        )
        if lazy.togo_key != togo_key:
            cap, sf, B = enc.spec.max_togo, enc.state_size, enc.belief_size
            ks = np.minimum([self.guide.togo(k) for k in range(lazy.shape[1])], cap)
            lazy.KW[:] = _togo_features(ks, cap) @ net.W[0][sf + B :]
            lazy.togo_key = togo_key
        b = self.root_belief  # then: reset, and the belief's first-layer part
        if isinstance(b, ParticleBelief) and type(b).features is ParticleBelief.features:
            x = b.particles
            lazy.begin_particles(
                x if x.dtype == np.float64 else x.astype(np.float64), b.weights, quantile_levels(enc.spec.quantiles)
            )
        else:
            lazy.begin(enc.belief_part(b))
        self.tables += 1
        return lazy

    def _rows(self, lowered, enc, net) -> tuple:
        """The readable entries ``(rows_s, rows_k)`` of this search, their belief-free first-layer part ``(R, H)``
        and the net as compiled arrays (a LoweredNet), memoised."""
        depth = self._depth
        s0 = lowered.state_id(self._root_state)
        key = (id(lowered), s0, depth, id(net), self.guide.togo(1))  # togo(1): the offset, or a goal net's root_togo
        got = _ROWS.get(key)
        if got is not None and got[0] is lowered and got[1] is net:
            return got[2]
        from hybridsa.planners.search.compiled.net import LoweredNet

        layers = _layers(lowered, s0, depth)  # layer 0, the root, for the prior (its value is never read)
        rows_s = np.concatenate([layers[d] for d in range(depth)])
        rows_k = np.concatenate([np.full(len(layers[d]), depth - d) for d in range(depth)]).astype(np.int64)
        cap, sf, B = enc.spec.max_togo, enc.state_size, enc.belief_size
        ks = np.minimum(np.array([self.guide.togo(k) for k in range(depth + 1)], dtype=np.int64)[rows_k], cap)
        togo = _togo_features(ks, cap)
        st = _state_table(self.model, lowered, enc)
        W1 = net.W[0]
        with _single_blas_thread():
            base = st[rows_s] @ W1[:sf] + togo @ W1[sf + B :] + net.b[0]
        low = LoweredNet.of(net)
        if len(_ROWS) > 1024:
            _ROWS.clear()
        _ROWS[key] = (lowered, net, (rows_s, rows_k, base, low))
        return rows_s, rows_k, base, low


def _lazy_table(model, lowered, enc, net, prior: bool, mix: float, K: int):
    """The process's LazyNetTable for (lowered model, net, prior, mix) with at least K columns (memoised)."""
    from hybridsa.planners.search.compiled.net import LazyNetTable, LoweredNet

    key = (id(lowered), id(net), bool(prior), float(mix))
    got = _LAZY.get(key)
    if got is not None and got[0] is lowered and got[1] is net and got[2].shape[1] >= K:
        return got[2]
    sf, B = enc.state_size, enc.belief_size
    with _single_blas_thread():
        SW = _state_table(model, lowered, enc) @ net.W[0][:sf]
    H = SW.shape[1]
    lazy = LazyNetTable(
        LoweredNet.of(net), SW, np.zeros((K, H)), np.zeros(H), lowered.num_actions, prior, mix, WB=net.W[0][sf : sf + B]
    )
    if len(_LAZY) > 64:
        _LAZY.clear()
    _LAZY[key] = (lowered, net, lazy)
    return lazy


_LAZY: dict = {}


def _togo_features(ks: np.ndarray, cap: int) -> np.ndarray:
    """The encoder's steps-to-go part ``[k / K, one-hot(k)]`` of each ``ks`` (already capped at K), shape (n, K + 2)."""
    return np.concatenate([(ks / cap)[:, None], np.eye(cap + 1)[ks]], axis=1)


class _TableBuffer:
    """One search's table, reused by the next: only the entries the last search wrote are reset.

    Why: the tables are dense over all states (seq_3x10's joint model: 10,648 states, a 5.6 MB prior
    table), and allocating and filling them anew took ~1 ms of a 2 ms guided decision, while a search
    writes a few hundred entries.  The table returned is the same array each time: the kernel reads it
    during the search it was built for only.
    """

    def __init__(self):
        self.array, self._rows = None, None

    def take(self, shape: tuple, fill: float, rows_s: np.ndarray, rows_k: np.ndarray) -> np.ndarray:
        """The buffer of ``shape`` with every entry ``fill`` again, ready for ``[rows_s, rows_k]`` to be written."""
        a = self.array
        if a is None or a.shape != shape:
            a = self.array = np.full(shape, fill)
        elif self._rows is not None:
            a[self._rows] = fill
        self._rows = (rows_s, rows_k)
        return a


_ROWS: dict = {}
_NO_PRIOR = np.zeros((1, 1, 1))  # the kernel's placeholder when a table has no prior


def reachable_layers(lowered, s0: int, depth: int) -> list[np.ndarray]:
    """``layers[d]``: the lowered states reachable from ``s0`` in exactly ``d`` steps, d = 0 .. depth - 1.

    Through any hidden index and any action (a superset of what a search visits), never through an
    outcome that ends the episode (nothing is evaluated after it).  Each layer is sorted, int64.
    """
    X, A = lowered.num_hidden, lowered.num_actions
    rs, s2s, done = lowered.row_start, lowered.out_s2, lowered.out_done
    cur = np.array([int(s0)], dtype=np.int64)
    layers = [cur]
    xa = (np.arange(X)[:, None] * A + np.arange(A)[None, :]).ravel()
    for _ in range(1, depth):
        if lowered.bit_rows:  # every row of (s, a): the one row, or both of the bit it reads
            j = (cur[:, None] * A + np.arange(A)[None, :]).ravel()
            base, bit = lowered.row_base[j], lowered.row_bit[j]
            rows = np.concatenate([base, base[bit >= 0] + 1])
        else:
            rows = (cur[:, None] * (X * A) + xa[None, :]).ravel()
        lo, hi = rs[rows], rs[rows + 1]
        n = hi - lo
        starts = np.repeat(lo - np.cumsum(n) + n, n)
        idx = starts + np.arange(int(n.sum()))
        cur = np.unique(s2s[idx][~done[idx]])
        layers.append(cur)
    return layers


# Reachable layers per (lowered model, root, depth): an episode asks the same few roots again; the
# state-feature table per model: encoding all 10,648 joint states costs ~0.1 s, once.
_LAYERS: dict = {}


def _layers(lowered, s0: int, depth: int) -> list[np.ndarray]:
    key = (id(lowered), s0, depth)
    got = _LAYERS.get(key)
    if got is None or got[0] is not lowered:
        if len(_LAYERS) > 4096:
            _LAYERS.clear()
        got = _LAYERS[key] = (lowered, reachable_layers(lowered, s0, depth))
    return got[1]


def _state_table(model, lowered, encoder) -> np.ndarray:
    """The encoder's state features of every lowered id, shape (S, S_f), memoised per model."""

    def compute() -> np.ndarray:
        decode = lowered.state_decoder
        if lowered.state_encoder is not None and decode is None:
            raise TypeError(
                "RootNetValue needs the model states of the lowered ids: this lowered model has a "
                "state_encoder but no state_decoder"
            )
        states = range(lowered.num_states) if decode is None else (decode(i) for i in range(lowered.num_states))
        return np.stack([encoder.state_part(s) for s in states])

    return per_model(model, ("state_table", encoder.state_size, lowered.num_states), compute)


_BLAS = None


class RootNetPrior(ActionPrior):
    """The Python engine's twin of :meth:`RootNetValue.compiled_prior`: the policy head at the root's belief.

    It reads the root belief and steps to go from the :class:`RootNetValue` it serves (whose
    ``start_search`` the engine calls first), so both plug-ins see the same search.
    """

    def __init__(self, leaf: RootNetValue):
        self.leaf = leaf

    def probabilities(self, s, actions, belief, depth: int) -> list[float]:
        g, leaf = self.leaf.guide, self.leaf
        p = g.policy(s, leaf.root_belief, g.togo(leaf._depth - depth), actions)
        if leaf.prior_mix:
            p = (1.0 - leaf.prior_mix) * p + leaf.prior_mix / len(actions)
        return p.tolist()


def _single_blas_thread():
    """A context with OpenBLAS on one thread.  Why: a search's table is a few hundred rows, and on a busy
    2-core machine multi-threaded OpenBLAS took 29 ms for the sa_simplex table against 2 ms on one thread
    (the threads spin-wait for cores the other processes hold)."""
    global _BLAS
    if _BLAS is None:
        from threadpoolctl import ThreadpoolController

        _BLAS = ThreadpoolController()
    return _BLAS.limit(limits=1, user_api="blas")
