"""Guided search: the network enters the one MCTS engine as a PUCT prior and a leaf evaluator.

* :class:`NetPrior` (``needs_belief = True``): PUCT probabilities from the policy head at the
  node's belief, optionally mixed with uniform.
* :class:`NetValue` (``needs_belief = True``): the value head at the node's belief replaces the
  random rollout; optionally a short rollout driven by the policy head comes first.
* :class:`Guide`: the one forward pass both share.  The engine asks the prior and then the
  evaluator about the same new node, so the second call is a hit on the last-call slot; equal
  feature vectors (the same belief reached by other histories, common with exact beliefs) hit a
  memo keyed by the vector's bytes.  Single calls run in numpy (:class:`~hybridsa.learn.nets.NumpyNet`).

Guided search is the engine composed with these two plug-ins (:func:`guided_mcts`), not a
subclass of it. Steps to go: the engine passes the evaluator ``depth_left`` and the prior the
node's depth; the plug-ins' ``start_search`` hook sets the guide's ``root_togo`` (the search depth
of this ``plan``), so both become ``root_togo - depth``.

Checkpoints are loaded lazily, at the first ``plan``, so planners build without one; a missing or
incompatible checkpoint then fails naming the checkpoint's domain and feature size and the problem's.
"""

from __future__ import annotations

import os
import stat

import numpy as np

from hybridsa.learn.checkpoint import CheckpointError, load_checkpoint
from hybridsa.learn.features import FeatureEncoder, FeatureSpec
from hybridsa.learn.nets import BeliefNet, NetConfig, NumpyNet, masked_softmax
from hybridsa.planners.evaluators import LeafEvaluator
from hybridsa.planners.factory import budgetless
from hybridsa.planners.mcts import MCTS, MCTSSettings
from hybridsa.planners.policies import PolicyPlanner
from hybridsa.types import ImpossibleObservation

_LOADED: dict = {}


def _file_key(checkpoint: str | os.PathLike) -> tuple:
    """``(path, (device, inode, size, mtime))``: the memos below are keyed by the second part, which names the file
    whatever path reaches it and changes when it is rewritten (in place, or atomically by a rename).

    One ``stat`` and no path resolution: this runs in the first decision of every episode's planner, where
    ``Path.resolve`` (an ``lstat`` per path component) cost ~0.1 ms.
    """
    path = os.path.abspath(os.path.expanduser(os.fspath(checkpoint)))
    try:
        st = os.stat(path)
    except OSError:
        st = None
    if st is None or not stat.S_ISREG(st.st_mode):
        raise CheckpointError(f"checkpoint {str(checkpoint)!r} does not exist (train one with "
                              f"python train/train.py domain=<domain>, or pass checkpoint=...)")
    return path, (st.st_dev, st.st_ino, st.st_size, st.st_mtime_ns)


def _read(checkpoint: str | os.PathLike) -> dict:
    """Load (and memoise by file, size and mtime: the eval loop builds a planner per episode)."""
    path, key = _file_key(checkpoint)
    if key not in _LOADED:
        _LOADED.clear()
        _LOADED[key] = load_checkpoint(path)
    return _LOADED[key]


# The checked net and encoder per (file, model, prior, domain, initial state): the eval loop builds
# a planner per episode, and rebuilding them cost 7-22 ms inside each episode's first decision (under
# a seconds budget, search time lost to guided search alone).  Values hold the model and prior so an
# id reused by a new object cannot hit a stale entry.
_GUIDES: dict = {}


def net_from_payload(payload: dict) -> BeliefNet:
    meta = payload["meta"]
    import torch
    with torch.random.fork_rng():  # the init is overwritten: keep the caller's torch stream untouched
        net = BeliefNet(meta["feature_size"], meta["num_actions"], NetConfig(**meta["net"]))
    net.load_state_dict(payload["net"])
    net.eval()
    return net


class Guide:
    """Network outputs for ``(s, belief, togo)``, memoised.

    Args:
        net: a :class:`NumpyNet`.
        encoder: the :class:`FeatureEncoder` the net was trained with.
        cache_size: entries of the feature-bytes memo (it stops growing when full).
    """

    def __init__(self, net: NumpyNet | None, encoder: FeatureEncoder | None, cache_size: int = 200_000,
                 meta: dict | None = None, loader=None):
        self.net, self.encoder, self.cache_size = net, encoder, cache_size
        self.meta = meta or {}
        self.root_togo = 1
        self.calls = self.forwards = 0
        self._memo: dict = {}
        self._last = (None, None, None, None)
        self._loader = loader

    @classmethod
    def lazy(cls, checkpoint: str | os.PathLike | None, problem) -> Guide:
        """A guide that loads ``checkpoint`` for ``problem`` at its first :meth:`ensure`."""
        def load():
            if checkpoint is None:
                raise CheckpointError("guided MCTS needs a checkpoint (checkpoint=PATH)")
            return load_guide(checkpoint, problem)
        return cls(None, None, loader=load)

    def ensure(self) -> None:
        """Load the network now if this guide was made lazily (raises CheckpointError)."""
        if self.net is None:
            loaded = self._loader()
            self.net, self.encoder, self.cache_size, self.meta = (loaded.net, loaded.encoder, loaded.cache_size,
                                                                  loaded.meta)

    def outputs(self, s, belief, togo: int) -> tuple[float, np.ndarray]:
        """``(value, logits (A,))`` at ``(s, belief)`` with ``togo`` steps to go."""
        self.calls += 1
        lb, ls, lt, out = self._last
        if lb is belief and ls == s and lt == togo:
            return out
        # Beliefs with a canonical key are memoised before their features are computed (the
        # features of a polynomial belief project it to a fixed degree: the costly part).
        key_fn = getattr(belief, "key", None)
        key = (s, togo, key_fn()) if key_fn is not None else None
        out = self._memo.get(key) if key is not None else None
        if out is None:
            f = self.encoder(s, belief, togo)
            fkey = f.tobytes()
            out = self._memo.get(fkey)
            if out is None:
                self.forwards += 1
                out = self.net(f)
                if len(self._memo) < self.cache_size:
                    self._memo[fkey] = out
            if key is not None and len(self._memo) < self.cache_size:
                self._memo[key] = out
        self._last = (belief, s, togo, out)
        return out

    def episode_togo(self, t: int, start: int | None = None) -> int:
        """The steps-to-go input at decision ``t`` (0-based) of an episode that starts with ``start`` decisions
        (default the checkpoint's ``togo_start``): ``start - t`` (at least 1), or ``start`` at every decision of a
        continuing problem, whose targets were all recorded with it."""
        start = int(self.meta.get("togo_start", 1)) if start is None else int(start)
        return start if not self.meta.get("finite_horizon", True) else max(start - t, 1)

    def togo(self, k: int) -> int:
        """The steps-to-go input for a node with ``k`` steps of search left.

        On a finite-horizon problem that is ``k``.  On a goal problem (meta ``finite_horizon`` False)
        the trainer records every target with the root's search depth (there is no horizon to count
        down), so the net has only seen that one value: a leaf asks it with the root's ``root_togo``
        too, the value to go of a problem whose end is the goal, not a step count.  (Asked with
        ``k`` instead, the steps-to-go one-hot reaches slots no target ever set.)
        """
        return int(k) if self.meta.get("finite_horizon", True) else int(self.root_togo)

    def policy(self, s, belief, togo: int, actions) -> np.ndarray:
        """Policy-head probabilities over ``actions`` (legal ones), shape (len(actions),)."""
        return masked_softmax(self.outputs(s, belief, togo)[1], actions)


def load_guide(checkpoint: str | os.PathLike, problem=None, model=None, prior=None, cache_size: int = 200_000) -> Guide:
    """Build a :class:`Guide` from a checkpoint for ``problem`` (or ``model`` + ``prior``).

    Raises:
        CheckpointError: missing/corrupt file, or trained for another domain, feature size or
            action count (both sides are named).
    """
    model = problem.model if problem is not None else model
    prior = problem.prior if problem is not None else prior
    fkey = _file_key(checkpoint)[1]
    info = getattr(problem, "info", None) or {}
    scalars = tuple(sorted((k, v) for k, v in info.items() if isinstance(v, (bool, int, float, str))))
    key = (fkey, id(model), id(prior), getattr(problem, "name", None),
           getattr(problem, "initial_state", None), getattr(problem, "max_steps", None), scalars)
    got = _GUIDES.get(key)
    if got is not None and got[0] is model and got[1] is prior:
        net, enc, meta = got[2]
        return Guide(net, enc, cache_size, meta)
    payload = _read(checkpoint)
    meta = payload["meta"]
    s0 = problem.initial_state if problem is not None else meta.get("initial_state", 0)
    try:
        enc = FeatureEncoder(model, prior, FeatureSpec(**meta["features"]), s0)
        size = enc.size
    except (ValueError, TypeError) as err:
        enc, size = None, f"unencodable ({err})"
    name = problem.name if problem is not None else meta["domain"]
    mine = (f"domain {meta['domain']!r} (feature size {meta['feature_size']}, {meta['num_actions']} actions, "
            f"{meta['belief_type']})")
    theirs = (f"domain {name!r} (feature size {size}, {model.num_actions} actions, {type(prior).__name__})")
    if enc is None or name != meta["domain"] or size != meta["feature_size"] or model.num_actions != meta["num_actions"]:
        raise CheckpointError(f"checkpoint {str(checkpoint)!r} is incompatible: it was trained on {mine}, "
                              f"but this problem is {theirs}")
    # A net learnt on other parameters of the same domain (Ch.6's sigma, n_t) is refused by name: its values are
    # another problem's.  Checkpoints from before "problem_info" was recorded are not checked.
    for k, trained in (meta.get("problem_info") or {}).items():
        if k in info and isinstance(info[k], (bool, int, float, str)) and info[k] != trained:
            raise CheckpointError(f"checkpoint {str(checkpoint)!r} was trained on domain {meta['domain']!r} with "
                                  f"{k} = {trained!r}, but this problem has {k} = {info[k]!r}")
    # A value head learnt for one horizon is wrong for another (steps to go past its cap look alike).
    trained_h, this_h = meta.get("max_steps"), getattr(problem, "max_steps", None)
    if problem is not None and problem.finite_horizon and trained_h is not None and trained_h != this_h:
        raise CheckpointError(f"checkpoint {str(checkpoint)!r} was trained for a horizon of {trained_h} decisions "
                              f"on domain {meta['domain']!r}, but this problem has {this_h}")
    net = NumpyNet(net_from_payload(payload))
    if len(_GUIDES) > 16:
        _GUIDES.clear()
    _GUIDES[key] = (model, prior, (net, enc, meta))
    return Guide(net, enc, cache_size, meta)


class NetPrior:
    """PUCT prior from the policy head: ``(1 - mix) * softmax(logits) + mix * uniform``."""

    needs_belief = True

    def __init__(self, guide: Guide | None = None, mix: float = 0.0):
        if not 0.0 <= mix <= 1.0:
            raise ValueError(f"prior mix must lie in [0, 1], got {mix}")
        self.guide, self.mix = guide, mix

    def start_search(self, s, belief, steps_to_go: int) -> None:
        """Engine hook: load the net if needed and count steps to go from this root."""
        self.guide.ensure()
        self.guide.root_togo = steps_to_go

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

    def start_search(self, s, belief, steps_to_go: int) -> None:
        """Engine hook: load the net if needed and count steps to go from this root."""
        self.guide.ensure()
        self.guide.root_togo = steps_to_go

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
        ``(LoweredNet, LoweredFeatures)`` (hybridsa/planners/compiled/net.py): the NumpyNet's float64
        weights, and the encoder's state part tabulated for every observable state.

    Raises:
        CheckpointError: as :meth:`Guide.ensure`; TypeError: a guide trained on another belief type.
    """
    from hybridsa.planners.compiled.net import LoweredFeatures, LoweredNet

    guide.ensure()
    net, enc = guide.net, guide.encoder
    if enc.belief_type != "CategoricalBelief" or enc.belief_size != lowered.num_hidden:
        raise TypeError(f"the compiled guide needs a net trained on CategoricalBelief features of width "
                        f"{lowered.num_hidden}, this one was trained on {enc.belief_type} of width {enc.belief_size}")
    table = np.stack([enc.state_part(s) for s in range(lowered.num_states)])
    fixed_togo = not guide.meta.get("finite_horizon", True)
    return LoweredNet.of(net), LoweredFeatures(table, int(enc.spec.max_togo), fixed_togo)


def compiled_refusal(problem, rollout_steps: int = 0) -> str | None:
    """Why guided search on ``problem`` does not run compiled (None: it does).

    It compiles for a model lowering with a categorical hidden index and a CategoricalBelief prior
    (hybridsa/planners/compiled/guided.py says why the other beliefs do not).
    """
    try:
        from hybridsa.planners.compiled.guided import guided_refusal  # numba: imported only here
    except ImportError as err:
        return f"needs numba ({err})"
    return guided_refusal(problem.model, problem.prior)


BELIEF_AT = ("node", "root")


def guided_mcts(problem, seed: int, settings: MCTSSettings, checkpoint: str | None = None,
                rollout_steps: int = 0, prior_mix: float = 0.0, guide: Guide | None = None,
                backend: str = "auto", belief_at: str = "node", root_prior: bool = True):
    """Guided search: the engine with the value head as leaf value and (PUCT) the policy head as prior.

    A planner factory (conf/planner/pomcp_guided.yaml): ``make(problem, seed, settings, **kwargs)``.

    Args:
        problem: the Problem (its name and prior are checked against the checkpoint).
        settings: MCTSSettings; the net prior is used when ``selection == "puct"``.
        checkpoint: path of a checkpoint written by train/train.py (loaded at the first ``plan``).
        rollout_steps, prior_mix: see :class:`NetValue`, :class:`NetPrior`.
        guide: an already loaded :class:`Guide` (then ``checkpoint`` is ignored; self-play passes one).
        backend: "python" (the engine with NetValue / NetPrior), "compiled" (the network in the numba
            kernel, hybridsa/planners/compiled/guided.py; refuses what does not compile, naming why) or
            "auto" (compiled where it compiles). ``PlanResult.info["engine"]`` says which ran.
        belief_at: "node" (the net at every new node's own belief: value leaf and PUCT prior) or
            "root" (:class:`~hybridsa.learn.root_leaf.RootNetValue`: the value head at the root's
            belief, tabulated per search, and under PUCT the policy head there as prior; it compiles for every belief family
            whose model lowers, where "node" compiles for categorical beliefs only).
        root_prior: with ``belief_at="root"`` and PUCT, the policy head at the root's belief as the
            prior (tabulated per state and steps left like the value); False: a uniform prior.

    Returns:
        an :class:`~hybridsa.planners.mcts.MCTS` or a
        :class:`~hybridsa.planners.compiled.guided.CompiledGuidedMCTS` (the same public API).
    """
    from dataclasses import replace

    from hybridsa.planners.factory import BACKENDS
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
            from hybridsa.planners.compiled.guided import CompiledGuidedMCTS
            from hybridsa.planners.compiled.planner import lowered_of
            lowered = lowered_of(problem.model)
            return CompiledGuidedMCTS(problem.model, st, guide=lambda: lower_guide(guide, lowered),
                                      prior_mix=prior_mix if settings.selection == "puct" else 0.0,
                                      rollout_steps=rollout_steps)
        if backend == "compiled":
            raise ValueError(f"backend 'compiled': guided search on {problem.name!r} does not compile: {reason}; "
                             "use backend=auto or python")
    prior = NetPrior(guide, prior_mix) if settings.selection == "puct" else None
    return MCTS(problem.model, st, evaluator=NetValue(guide, rollout_steps), prior=prior)


def _root_leaf_mcts(problem, settings: MCTSSettings, guide: Guide, backend: str, root_prior: bool,
                    prior_mix: float):
    """Guided search with the frozen-belief leaf (``belief_at="root"``), compiled where the model lowers."""
    from hybridsa.learn.root_leaf import RootNetPrior, RootNetValue
    from hybridsa.planners.evaluators import UniformPrior

    puct = settings.selection == "puct"
    leaf = RootNetValue(guide, prior=puct and root_prior, prior_mix=prior_mix)
    if backend != "python":
        from hybridsa.planners.compiled.planner import CompiledMCTS, can_compile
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
            self.guide = load_guide(self.checkpoint, self.problem) if self.problem is not None else \
                load_guide(self.checkpoint, model=self.model, prior=belief)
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
