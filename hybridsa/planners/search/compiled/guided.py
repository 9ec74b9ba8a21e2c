"""Guided search compiled: :class:`CompiledGuidedMCTS`, the engine with the network in the kernel.

The Python reference is ``hybridsa.learn.guided.guided_mcts``: the engine (planners/mcts.py) with
``NetValue`` (the value head at a new node's belief) as leaf evaluator and, under PUCT,
``NetPrior`` (the policy head's masked softmax, mixed with uniform) as prior.  Here the loop is the
one kernel (hybridsa/planners/search/compiled/kernel.py) with a guide
(:mod:`~hybridsa.planners.search.compiled.guided_leaf`), which tracks each node's
categorical belief in a ``(N, X)`` array and runs the MLP at every expansion; the network comes
as arrays (:class:`~hybridsa.planners.search.compiled.net.LoweredNet`,
:class:`~hybridsa.planners.search.compiled.net.LoweredFeatures`), which ``hybridsa.learn.guided``
exports from the checkpoint (this layer imports no torch).

Which configurations compile (:func:`guided_refusal` names the reason when one does not): a
model lowered with a categorical hidden index and constant rows (TabularPOMDP, CompiledSOSAS:
Tiger, UAV, the skill game) and a :class:`~hybridsa.beliefs.categorical.CategoricalBelief`.
Polynomial, particle and Dirichlet beliefs run on the Python engine: their updates (θ-polynomial
products, reweighting and resampling) and features (Bernstein projection, quantiles) are a
kernel each, and their Python updates, not the network, dominate those searches.
"""

from __future__ import annotations

from collections.abc import Callable, Hashable

import numpy as np

from hybridsa.beliefs.categorical import CategoricalBelief
from hybridsa.planners.search.compiled.belief import outcome_probs
from hybridsa.planners.search.compiled.guided_leaf import LoweredGuide
from hybridsa.planners.search.compiled.net import LoweredFeatures, LoweredNet, build_features, masked_prior, net_forward
from hybridsa.planners.search.compiled.net_memo import grown, new_memo
from hybridsa.planners.search.compiled.planner import CompiledMCTS, lowered_of
from hybridsa.planners.search.compiled.tree import CompiledTree, subtree_order
from hybridsa.planners.search.mcts import MCTSSettings
from hybridsa.types import Belief, Budget, PlanResult

GuideArrays = tuple[LoweredNet, LoweredFeatures]
#: Initial slots of the network-output memo.  A 65536-slot table from the start measured slower (median of 7,
#: noisy) on 2000-simulation searches than 4096, likely its first-touch page faults, so it grows with use.
MEMO_START = 1 << 12


def guided_refusal(model, belief=None) -> str | None:
    """Why guided search on ``model`` with beliefs like ``belief`` does not compile, or None if it does."""
    if not hasattr(model, "lower"):
        return f"{type(model).__name__} has no lower()"
    try:
        L = lowered_of(model)
    except (ValueError, TypeError, KeyError, AttributeError) as err:
        return f"{type(model).__name__} does not lower ({err})"
    if L.hidden != "categorical" or not np.all(L.row_const):
        return (
            f"{type(model).__name__} lowers with hidden kind {L.hidden!r}; node beliefs compile only for a "
            "categorical hidden index with constant rows"
        )
    if belief is not None and not isinstance(belief, CategoricalBelief):
        return f"node beliefs compile only for CategoricalBelief, not {type(belief).__name__}"
    return None


class GuidedTree(CompiledTree):
    """A :class:`CompiledTree` with each node's belief ``node_belief (N, X)`` and its edges'
    PUCT prior ``edge_prior (N, A)`` (slot order, as ``edge_n``); both grow and re-root with it."""

    def __init__(self, num_actions: int, num_observations: int, num_hidden: int, capacity: int = 4096):
        self.num_hidden = int(num_hidden)
        self.fresh_root = False  # new_root() sets it: the root's prior is still to be computed
        super().__init__(num_actions, num_observations, capacity)

    def _alloc(self, n: int) -> None:
        super()._alloc(n)
        self.node_belief = np.zeros((n, self.num_hidden))
        self.edge_prior = np.zeros((n, self.num_actions))

    def _reset_nodes(self, lo: int, hi: int) -> None:
        super()._reset_nodes(lo, hi)
        self.node_belief[lo:hi] = 0.0
        self.edge_prior[lo:hi] = 0.0

    def new_root(self, s: int) -> None:
        super().new_root(s)
        self.fresh_root = True

    def _node_tables(self) -> tuple[np.ndarray, np.ndarray]:
        return self.node_belief, self.edge_prior

    def grow(self) -> None:
        b, p, n = self.node_belief, self.edge_prior, self.capacity
        super().grow()
        self.node_belief[:n], self.edge_prior[:n] = b, p

    def reroot(self, new_root: int) -> None:
        order = subtree_order(self.child_head, self.node_next, int(new_root), self.num_nodes)
        b, p = self.node_belief[order], self.edge_prior[order]
        super().reroot(new_root)  # resets the freed nodes' tables too
        k = len(order)
        self.node_belief[:k], self.edge_prior[:k] = b, p
        self.fresh_root = False  # the kept root keeps the prior it got at expansion (as in Python)


class CompiledGuidedMCTS(CompiledMCTS):
    """Guided MCTS in the kernel, with the API of the Python engine.

    Args:
        model: a model lowering with a categorical hidden index (see :func:`guided_refusal`).
        settings: MCTSSettings; ``selection == "puct"`` uses the network's prior, "ucb1" none.
        guide: the network as ``(LoweredNet, LoweredFeatures)``, or a callable returning that pair,
            called at the first ``plan`` (checkpoints load lazily, as in the Python version).
        prior_mix: uniform share of the PUCT prior, in [0, 1].
        rollout_steps: greedy policy-head steps before the value head at a new leaf (``NetValue``'s).
        capacity: initial tree capacity (results do not depend on it).
        memo_slots: most slots of the network-output memo (a power of two; 1: no memo). It starts at
            MEMO_START slots, doubles when half full up to this, and lives as long as the planner, as the
            Python Guide's memo does; results do not depend on it.

    Raises:
        TypeError: a model that does not compile guided (the reason is named).
    """

    def __init__(
        self,
        model,
        settings: MCTSSettings | None = None,
        guide: GuideArrays | Callable[[], GuideArrays] | None = None,
        prior_mix: float = 0.0,
        rollout_steps: int = 0,
        capacity: int | None = None,
        memo_slots: int = 1 << 18,
        **overrides,
    ):
        reason = guided_refusal(model)
        if reason is not None:
            raise TypeError(f"compiled guided search: {reason}")
        if guide is None:
            raise TypeError("compiled guided search needs a guide: (LoweredNet, LoweredFeatures) or a callable")
        if not 0.0 <= prior_mix <= 1.0:
            raise ValueError(f"prior mix must lie in [0, 1], got {prior_mix}")
        if rollout_steps < 0:
            raise ValueError(f"rollout_steps must be >= 0, got {rollout_steps}")
        self.rollout_steps = int(rollout_steps)
        super().__init__(model, settings, capacity=capacity, **overrides)
        L = self.lowered
        self._out_p = outcome_probs(L)
        self.tree = GuidedTree(L.num_actions, L.num_observations, L.num_hidden, self.tree.capacity)
        self._guide, self.prior_mix = guide, float(prior_mix)
        self._net = self._feats = None
        self._steps_left: int | None = None  # the episode's, of the search in progress (plan)
        self._offset = 0  # steps to go beyond the search depth of that search (_run)
        self._memo_max = int(memo_slots)
        if self._memo_max < 1 or self._memo_max & (self._memo_max - 1):
            raise ValueError(f"memo_slots must be a power of two >= 1, got {memo_slots}")
        self._memo = new_memo(min(self._memo_max, MEMO_START), L.num_hidden, L.num_actions)
        self._counts = np.zeros(2, dtype=np.int64)  # network evaluations, forward passes

    def _resolve(self) -> None:
        if self._net is not None:
            return
        net, feats = self._guide() if callable(self._guide) else self._guide
        L = self.lowered
        D = feats.size(L.num_hidden)
        if net.in_size != D or net.num_actions != L.num_actions or feats.state_table.shape[0] != L.num_states:
            raise ValueError(
                f"the guide does not fit the model: the net takes {net.in_size} features and gives "
                f"{net.num_actions} logits, its state table has {feats.state_table.shape[0]} rows; the "
                f"model needs {D} features, {L.num_actions} actions and {L.num_states} states"
            )
        self._net = tuple(net)
        self._feats = (
            np.ascontiguousarray(feats.state_table, dtype=np.float64),
            int(feats.max_togo),
            bool(feats.fixed_togo),
        )

    def plan(self, s: Hashable, belief: Belief, budget: Budget | float, steps_left: int | None = None) -> PlanResult:
        """As :meth:`CompiledMCTS.plan`; ``info`` adds ``net_calls`` (network evaluations so far) and
        ``net_forwards`` (forward passes so far; the rest were memo hits), as the Python guide's.

        A finite-horizon net is asked with the steps left in the episode after each node, ``steps_left - depth``
        (the search depth ``min(max_depth, steps_left)`` only limits the simulation), as the Python engine's
        NetValue / NetPrior (Guide.start_search): the kernel passes ``max_depth - depth`` and the guide's
        ``feats`` carry the offset ``steps_left - max_depth`` (guided_leaf.py); a continuing problem (no
        ``steps_left``) or a goal problem's net (``fixed_togo``) has offset 0."""
        self._steps_left = steps_left
        res = super().plan(s, belief, budget, steps_left)
        res.info["net_calls"], res.info["net_forwards"] = int(self._counts[0]), int(self._counts[1])
        return res

    def _run(self, s: int, belief, budget: Budget, t0: float, depth: int) -> int:
        self._resolve()
        L, tree = self.lowered, self.tree
        probs = getattr(belief, "probs", None)
        if not isinstance(belief, CategoricalBelief) or probs.shape != (L.num_hidden,):
            raise TypeError(
                f"compiled guided search needs a CategoricalBelief over {L.num_hidden} hidden states, "
                f"got {type(belief).__name__}"
            )
        tree.node_belief[0] = probs  # as the Python engine sets the root's belief at every plan
        fixed = self._feats[2]
        self._offset = 0 if self._steps_left is None or fixed else int(self._steps_left) - int(depth)
        if tree.fresh_root:
            if self.settings.selection == "puct":
                self._root_prior(s, depth + self._offset)  # the root's steps left in the episode (NetPrior's)
            tree.fresh_root = False
        return super()._run(s, belief, budget, t0, depth)

    def _root_prior(self, s: int, togo: int) -> None:
        W1, Wm, B, Wh, bh, relu, _, _ = self._net
        feat = np.empty(W1.shape[0])
        build_features(self._feats[0], self._feats[1], s, self.tree.node_belief[0], togo, feat)
        out = np.empty(Wh.shape[1])
        net_forward(W1, Wm, B, Wh, bh, relu, feat, np.empty(W1.shape[1]), np.empty(W1.shape[1]), out)
        self._counts += 1
        L = self.lowered
        masked_prior(out, L.legal[s], L.legal_count[s], self.prior_mix, self.tree.edge_prior[0])

    def _kernel_extras(self) -> tuple:
        """``(None, guide)``: the network, its features with this search's steps-to-go offset (``(state_table,
        max_togo, fixed_togo, offset)``), its memo (grown when half full, so it is rebuilt per call) and counters
        (hybridsa/planners/search/compiled/guided_leaf.py)."""
        self._memo = grown(self._memo, self._memo_max)
        feats = (*self._feats, int(self._offset))
        return None, LoweredGuide(
            self._net, feats, self._memo, self._counts, self._out_p, self.prior_mix, self.rollout_steps
        )
