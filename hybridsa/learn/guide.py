"""The guide: a trained net and its feature encoder, loaded from a checkpoint, giving memoised network outputs.

:class:`Guide` is the one forward pass the guided-search plug-ins share (hybridsa/learn/guided.py: ``NetPrior``,
``NetValue``; hybridsa/learn/root_leaf.py: the frozen-belief leaf).  The engine asks the prior and then the
evaluator about the same new node, so the second call is a hit on the last-call slot; equal feature vectors (the
same belief reached by other histories, common with exact beliefs) hit a memo keyed by the vector's bytes.  Single
calls run in numpy (:class:`~hybridsa.learn.nets.NumpyNet`).

:func:`load_guide` reads a checkpoint and checks it against the problem (domain, feature size, horizon, the
domain's parameters), memoised per file and problem; a missing or incompatible checkpoint fails naming both.
"""

from __future__ import annotations

import os
import stat

import numpy as np

from hybridsa.learn.checkpoint import CheckpointError, load_checkpoint
from hybridsa.learn.features import FeatureEncoder, FeatureSpec
from hybridsa.learn.nets import BeliefNet, NetConfig, NumpyNet, masked_softmax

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
        raise CheckpointError(
            f"checkpoint {str(checkpoint)!r} does not exist (train one with "
            f"python train/train.py domain=<domain>, or pass checkpoint=...)"
        )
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

    def __init__(
        self,
        net: NumpyNet | None,
        encoder: FeatureEncoder | None,
        cache_size: int = 200_000,
        meta: dict | None = None,
        loader=None,
    ):
        self.net, self.encoder, self.cache_size = net, encoder, cache_size
        self.meta = meta or {}
        self.root_togo = 1
        self.togo_offset = 0  # steps left in the episode beyond the search depth (start_search)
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
            self.net, self.encoder, self.cache_size, self.meta = (
                loaded.net,
                loaded.encoder,
                loaded.cache_size,
                loaded.meta,
            )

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

    def start_search(self, depth: int, steps_left: int | None = None) -> None:
        """Count steps to go for a search of ``depth`` steps from a root with ``steps_left`` decisions left in the
        episode (None: a continuing problem, or unknown): :meth:`togo` then answers for the episode, not the search.

        Sets ``root_togo = depth`` and ``togo_offset = steps_left - depth`` (0 without ``steps_left``): the
        search depth is the simulation's limit, ``min(max_depth, steps_left)``, while a finite-horizon net was
        trained on the steps left *in the episode* (hybridsa/learn/selfplay.py records each target with them).
        """
        self.root_togo = int(depth)
        self.togo_offset = 0 if steps_left is None else int(steps_left) - int(depth)
        if self.togo_offset < 0:
            raise ValueError(f"a search of depth {depth} does not fit in {steps_left} steps left")

    def togo(self, k: int) -> int:
        """The steps-to-go input for a node with ``k`` steps of search left.

        On a finite-horizon problem that is ``k + togo_offset``: the steps left in the episode after the
        node, when the search was started with them (:meth:`start_search`; the search depth may stop short
        of the episode's end, ``max_depth < steps_left``), else ``k``.  On a goal problem (meta
        ``finite_horizon`` False) the trainer records every target with the root's search depth (there is
        no horizon to count down), so the net has only seen that one value: a leaf asks it with the root's
        ``root_togo`` too, the value to go of a problem whose end is the goal, not a step count.  (Asked
        with ``k`` instead, the steps-to-go one-hot reaches slots no target ever set.)
        """
        return int(k) + self.togo_offset if self.meta.get("finite_horizon", True) else int(self.root_togo)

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
    key = (
        fkey,
        id(model),
        id(prior),
        getattr(problem, "name", None),
        getattr(problem, "initial_state", None),
        getattr(problem, "max_steps", None),
        scalars,
    )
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
    mine = (
        f"domain {meta['domain']!r} (feature size {meta['feature_size']}, {meta['num_actions']} actions, "
        f"{meta['belief_type']})"
    )
    theirs = f"domain {name!r} (feature size {size}, {model.num_actions} actions, {type(prior).__name__})"
    if (
        enc is None
        or name != meta["domain"]
        or size != meta["feature_size"]
        or model.num_actions != meta["num_actions"]
    ):
        raise CheckpointError(
            f"checkpoint {str(checkpoint)!r} is incompatible: it was trained on {mine}, but this problem is {theirs}"
        )
    # A net learnt on other parameters of the same domain (Ch.6's sigma, n_t) is refused by name: its values are
    # another problem's.  Checkpoints from before "problem_info" was recorded are not checked.
    for k, trained in (meta.get("problem_info") or {}).items():
        if k in info and isinstance(info[k], (bool, int, float, str)) and info[k] != trained:
            raise CheckpointError(
                f"checkpoint {str(checkpoint)!r} was trained on domain {meta['domain']!r} with "
                f"{k} = {trained!r}, but this problem has {k} = {info[k]!r}"
            )
    # A value head learnt for one horizon is wrong for another (steps to go past its cap look alike).
    trained_h, this_h = meta.get("max_steps"), getattr(problem, "max_steps", None)
    if problem is not None and problem.finite_horizon and trained_h is not None and trained_h != this_h:
        raise CheckpointError(
            f"checkpoint {str(checkpoint)!r} was trained for a horizon of {trained_h} decisions "
            f"on domain {meta['domain']!r}, but this problem has {this_h}"
        )
    net = NumpyNet(net_from_payload(payload))
    if len(_GUIDES) > 16:
        _GUIDES.clear()
    _GUIDES[key] = (model, prior, (net, enc, meta))
    return Guide(net, enc, cache_size, meta)
