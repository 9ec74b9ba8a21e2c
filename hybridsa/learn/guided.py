"""Guided search: the network enters the one MCTS engine as a PUCT prior and a leaf evaluator.

* :class:`NetPrior` (``needs_belief = True``): PUCT probabilities from the policy head at the
  node's belief, optionally mixed with uniform.
* :class:`NetValue` (``needs_belief = True``): the value head at the node's belief replaces the
  random rollout; optionally a short rollout driven by the policy head comes first.
* :class:`~hybridsa.learn.guide.Guide` (hybridsa/learn/guide.py): the one forward pass both share.

Guided search is the engine composed with these two plug-ins (:func:`guided_mcts`), not a
subclass of it. Steps to go: the engine passes the evaluator ``depth_left`` (search steps left) and
the prior the node's depth; the plug-ins' ``start_search`` hook gives the guide the search depth of
this ``plan`` and the episode's ``steps_left`` (:meth:`~hybridsa.learn.guide.Guide.start_search`), so
both ask the net with ``steps_left - depth``, the steps left in the episode after the node, as the
targets were recorded (the search depth ``min(max_depth, steps_left)`` only limits the simulation).
Without ``steps_left`` (a continuing problem) that is ``search depth - depth``; a goal problem's net
(``finite_horizon`` False) is asked with the search depth at every node (``Guide.togo``).

Checkpoints are loaded lazily, at the first ``plan``, so planners build without one; a missing or
incompatible checkpoint then fails naming the checkpoint's domain and feature size and the problem's.
"""

from __future__ import annotations

import numpy as np

from hybridsa.learn.guide import Guide, load_guide
from hybridsa.learn.root_leaf import RootNetPrior, RootNetValue
from hybridsa.planners.baselines.policies import PolicyPlanner
from hybridsa.planners.make import budgetless
from hybridsa.planners.search.evaluators import UniformPrior
from hybridsa.planners.search.mcts import MCTS, MCTSSettings
from hybridsa.planners.search.plugins import ActionPrior, LeafEvaluator
from hybridsa.types import ImpossibleObservation


class NetPrior(ActionPrior):
    """PUCT prior from the policy head: ``(1 - mix) * softmax(logits) + mix * uniform``."""

    needs_belief = True

    def __init__(self, guide: Guide | None = None, mix: float = 0.0):
        if not 0.0 <= mix <= 1.0:
            raise ValueError(f"prior mix must lie in [0, 1], got {mix}")
        self.guide, self.mix = guide, mix

    def start_search(self, s, belief, depth: int, steps_left: int | None = None) -> None:
        """Engine hook: load the net if needed and count steps to go from this root (:meth:`Guide.start_search`:
        the episode's ``steps_left``, when given, not the search ``depth``)."""
        self.guide.ensure()
        self.guide.start_search(depth, steps_left)

    def probabilities(self, s, actions, belief, depth: int) -> list[float]:
        p = self.guide.policy(s, belief, self.guide.togo(self.guide.root_togo - depth), actions)
        if self.mix:
            p = (1.0 - self.mix) * p + self.mix / len(actions)
        return p.tolist()


class NetValue(LeafEvaluator):
    """Leaf value from the value head, after ``rollout_steps`` policy-head steps (0: none).

    Args:
        guide: the shared :class:`Guide` (it may load lazily: see :meth:`Guide.lazy`).
        rollout_steps: steps of a rollout driven by the policy head (greedy) before the value head.
    """

    needs_belief = True

    def __init__(self, guide: Guide | None = None, rollout_steps: int = 0):
        if rollout_steps < 0:
            raise ValueError(f"rollout_steps must be >= 0, got {rollout_steps}")
        self.guide, self.rollout_steps = guide, rollout_steps

    def start_search(self, s, belief, depth: int, steps_left: int | None = None) -> None:
        """Engine hook: load the net if needed and count steps to go from this root (:meth:`Guide.start_search`:
        the episode's ``steps_left``, when given, not the search ``depth``)."""
        self.guide.ensure()
        self.guide.start_search(depth, steps_left)

    def search_info(self) -> dict:
        """Engine hook: the network calls so far (merged into ``PlanResult.info``)."""
        return {"net_calls": self.guide.calls, "net_forwards": self.guide.forwards}

    def evaluate(self, s, x, depth_left, rng, belief=None):
        if depth_left <= 0:
            return 0.0
        if belief is None:
            raise ValueError("NetValue needs the node's belief (the engine passes it when needs_belief is True)")
        if not self.rollout_steps:
            return self.guide.outputs(s, belief, self.guide.togo(depth_left))[0]
        model, gamma, guide = self.model, self.discount, self.guide
        ret, disc = 0.0, 1.0
        for k in range(min(self.rollout_steps, depth_left)):
            acts = model.actions(s)
            a = acts[int(np.argmax(guide.policy(s, belief, guide.togo(depth_left - k), acts)))]
            s2, x, r, done, o = model.step(s, x, a, rng)
            ret += disc * r
            disc *= gamma
            if done:
                return ret
            try:
                belief = belief.update(s, a, s2, o)
            except ImpossibleObservation:
                pass  # an approximate belief can miss a sampled outcome; keep it
            s = s2
        left = depth_left - min(self.rollout_steps, depth_left)
        return ret + (disc * guide.outputs(s, belief, guide.togo(left))[0] if left > 0 else 0.0)


def lower_guide(guide: Guide, lowered) -> tuple:
    """The guide's network and feature layout as arrays for the compiled kernel.

    Args:
        guide: a :class:`Guide` (loaded now if lazy).
        lowered: the problem model's ``lower()`` (a categorical hidden index).

    Returns:
        ``(LoweredNet, LoweredFeatures)`` (hybridsa/planners/search/compiled/net.py): the NumpyNet's float64
        weights, and the encoder's state part tabulated for every observable state.

    Raises:
        CheckpointError: as :meth:`Guide.ensure`; TypeError: a guide trained on another belief type.
    """
    from hybridsa.planners.search.compiled.net import LoweredFeatures, LoweredNet

    guide.ensure()
    net, enc = guide.net, guide.encoder
    width = enc.belief_size if enc.summary is None else len(enc.summary)  # the X probabilities the kernel builds
    if enc.belief_type != "CategoricalBelief" or width != lowered.num_hidden:
        raise TypeError(
            f"the compiled guide needs a net trained on CategoricalBelief features of width "
            f"{lowered.num_hidden}, this one was trained on {enc.belief_type} of width {enc.belief_size}"
        )
    table = np.stack([enc.state_part(s) for s in range(lowered.num_states)])
    fixed_togo = not guide.meta.get("finite_horizon", True)
    low = LoweredNet.of(net)
    if enc.summary is not None:
        # The kernel's features hold the X probabilities; a summary is linear in them (probs @ M), so folding M
        # into the first layer's belief rows gives the same pre-activations with no kernel change.
        sf, F = enc.state_size, enc.belief_size
        low = low._replace(W1=np.concatenate([low.W1[:sf], enc.summary @ low.W1[sf : sf + F], low.W1[sf + F :]]))
    return low, LoweredFeatures(table, int(enc.spec.max_togo), fixed_togo)


def compiled_refusal(problem, rollout_steps: int = 0) -> str | None:
    """Why guided search on ``problem`` does not run compiled (None: it does).

    It compiles for a model lowering with a categorical hidden index and a CategoricalBelief prior
    (hybridsa/planners/search/compiled/guided.py says why the other beliefs do not).
    """
    try:
        from hybridsa.planners.search.compiled.guided import guided_refusal  # numba: imported only here
    except ImportError as err:
        return f"needs numba ({err})"
    return guided_refusal(problem.model, problem.prior)


BELIEF_AT = ("node", "root")


def guided_mcts(
    problem,
    seed: int,
    settings: MCTSSettings,
    checkpoint: str | None = None,
    rollout_steps: int = 0,
    prior_mix: float = 0.0,
    guide: Guide | None = None,
    backend: str = "auto",
    belief_at: str = "node",
    root_prior: bool = True,
):
    """Guided search: the engine with the value head as leaf value and (PUCT) the policy head as prior.

    A planner factory (conf/planner/pomcp_guided.yaml): ``make(problem, seed, settings, **kwargs)``.

    Args:
        problem: the Problem (its name and prior are checked against the checkpoint).
        settings: MCTSSettings; the net prior is used when ``selection == "puct"``.
        checkpoint: path of a checkpoint written by train/train.py (loaded at the first ``plan``).
        rollout_steps, prior_mix: see :class:`NetValue`, :class:`NetPrior`.
        guide: an already loaded :class:`Guide` (then ``checkpoint`` is ignored; self-play passes one).
        backend: "python" (the engine with NetValue / NetPrior), "compiled" (the network in the numba
            kernel, hybridsa/planners/search/compiled/guided.py; refuses what does not compile, naming why) or
            "auto" (compiled where it compiles). ``PlanResult.info["engine"]`` says which ran.
        belief_at: "node" (the net at every new node's own belief: value leaf and PUCT prior) or
            "root" (:class:`~hybridsa.learn.root_leaf.RootNetValue`: the value head at the root's
            belief, tabulated per search, and under PUCT the policy head there as prior; it compiles for every belief family
            whose model lowers, where "node" compiles for categorical beliefs only).
        root_prior: with ``belief_at="root"`` and PUCT, the policy head at the root's belief as the
            prior (tabulated per state and steps left like the value); False: a uniform prior.

    Returns:
        an :class:`~hybridsa.planners.search.mcts.MCTS` or a
        :class:`~hybridsa.planners.search.compiled.guided.CompiledGuidedMCTS` (the same public API).
    """
    from dataclasses import replace

    from hybridsa.planners.make import BACKENDS

    if backend not in BACKENDS:
        raise ValueError(f"backend must be one of {BACKENDS}, got {backend!r}")
    if belief_at not in BELIEF_AT:
        raise ValueError(f"belief_at must be one of {BELIEF_AT}, got {belief_at!r}")
    guide = guide if guide is not None else Guide.lazy(checkpoint, problem)
    st = replace(settings, seed=seed)
    if belief_at == "root":
        if rollout_steps:
            raise ValueError("belief_at='root' has no policy-head rollouts: set rollout_steps=0")
        return _root_leaf_mcts(problem, st, guide, backend, root_prior, prior_mix)
    if backend != "python":
        reason = compiled_refusal(problem, rollout_steps)
        if reason is None:
            from hybridsa.planners.search.compiled.guided import CompiledGuidedMCTS
            from hybridsa.planners.search.compiled.planner import lowered_of

            lowered = lowered_of(problem.model)
            return CompiledGuidedMCTS(
                problem.model,
                st,
                guide=lambda: lower_guide(guide, lowered),
                prior_mix=prior_mix if settings.selection == "puct" else 0.0,
                rollout_steps=rollout_steps,
            )
        if backend == "compiled":
            raise ValueError(
                f"backend 'compiled': guided search on {problem.name!r} does not compile: {reason}; "
                "use backend=auto or python"
            )
    prior = NetPrior(guide, prior_mix) if settings.selection == "puct" else None
    return MCTS(problem.model, st, evaluator=NetValue(guide, rollout_steps), prior=prior)


def _root_leaf_mcts(problem, settings: MCTSSettings, guide: Guide, backend: str, root_prior: bool, prior_mix: float):
    """Guided search with the frozen-belief leaf (``belief_at="root"``), compiled where the model lowers."""
    puct = settings.selection == "puct"
    leaf = RootNetValue(guide, prior=puct and root_prior, prior_mix=prior_mix)
    if backend != "python":
        from hybridsa.planners.search.compiled.planner import CompiledMCTS, can_compile

        if hasattr(problem.model, "lower") and can_compile(problem.model):
            return CompiledMCTS(problem.model, settings, evaluator=leaf, prior=UniformPrior() if puct else None)
        if backend == "compiled":
            raise ValueError(f"backend 'compiled': {problem.name!r}'s model does not lower; use backend=auto or python")
    prior = (RootNetPrior(leaf) if leaf.prior else UniformPrior()) if puct else None
    return MCTS(problem.model, settings, evaluator=leaf, prior=prior)


class NetGreedyPolicy:
    """The policy head alone, greedy (a fixed policy: :func:`net_greedy`).

    Steps to go are counted from the start of the episode (``reset``): ``meta["togo_start"]``
    (the trained problem's horizon, or the search depth for continuing problems) minus the steps taken.

    Args:
        model: the planning model.
        checkpoint: a train/train.py checkpoint (loaded at the first ``act``).
        guide: an already loaded :class:`Guide` (then ``checkpoint`` is not read).
        problem: when given, the checkpoint is checked against it like guided search's (domain name,
            feature size, horizon); without it only the feature size and action count are.
    """

    def __init__(self, model, checkpoint: str, guide: Guide | None = None, problem=None):
        self.model, self.checkpoint, self.guide, self.t = model, checkpoint, guide, 0
        self.problem = problem

    def reset(self) -> None:
        self.t = 0

    def act(self, s, belief, rng=None) -> int:
        if self.guide is None:
            self.guide = (
                load_guide(self.checkpoint, self.problem)
                if self.problem is not None
                else load_guide(self.checkpoint, model=self.model, prior=belief)
            )
        togo = self.guide.episode_togo(self.t)
        self.t += 1
        acts = self.model.actions(s)
        return int(acts[int(np.argmax(self.guide.policy(s, belief, togo, acts)))])


@budgetless
def net_greedy(problem, seed: int, settings: MCTSSettings, checkpoint: str):
    """Planner factory (conf/planner/net_greedy.yaml): the policy head alone, greedy, budgetless.

    The checkpoint is checked against ``problem`` at the first decision: a net trained on another
    domain or for another horizon is refused naming both (:func:`load_guide`).
    """
    return PolicyPlanner(problem.model, NetGreedyPolicy(problem.model, checkpoint, problem=problem), seed=seed)
