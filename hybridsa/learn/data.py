"""Training targets as TensorDicts in a torchrl replay buffer.

Every target row is ``features (D,) float32``, ``value () float32`` (reward units), ``policy (A,)
float32`` (a distribution over actions, zero where illegal), ``mask (A,) bool`` (legal actions).
Two sources:

* :func:`exact_targets`: every entry of the exact solver's de-duplicated belief tree
  (``planners/exact.py``): V* and the greedy distribution of Q* (ties split), where the instance
  is small enough (:class:`~hybridsa.planners.solvers.exact.ExactTooLarge` otherwise);
* :func:`search_targets`: the root of each decision of self-play episodes (see
  :mod:`hybridsa.learn.selfplay`): the root value (or the return that followed) and the root's
  visit distribution, as in AlphaZero/BetaZero policy iteration.

The buffer is stored in checkpoints through :func:`buffer_state` (``state_dict`` with the unfilled
rows zeroed; it writes the whole preallocated capacity, so capacities stay modest).
"""

from __future__ import annotations

import numpy as np
import torch
from tensordict import TensorDict
from torchrl.data import LazyTensorStorage, TensorDictReplayBuffer
from torchrl.data.replay_buffers.samplers import RandomSampler

from hybridsa.learn.features import FeatureEncoder
from hybridsa.planners.solvers.exact import ExactSolver


def make_buffer(capacity: int, batch_size: int) -> TensorDictReplayBuffer:
    """A replay buffer of target rows (uniform sampling with replacement; global torch RNG)."""
    if capacity < 1 or batch_size < 1:
        raise ValueError(f"buffer capacity and batch_size must be >= 1, got {capacity}, {batch_size}")
    return TensorDictReplayBuffer(storage=LazyTensorStorage(capacity), sampler=RandomSampler(), batch_size=batch_size)


def buffer_state(buffer: TensorDictReplayBuffer) -> dict:
    """``buffer.state_dict()`` with the rows past the buffer's length set to zero.

    The lazy storage preallocates its whole capacity with ``torch.empty_like`` at the first
    ``extend``: the rows not yet written hold whatever memory was there, so two identical runs
    wrote checkpoints with different bytes.  Those rows are never sampled (the sampler draws
    below the length) and are overwritten by later ``extend`` calls, so zeroing them in place
    changes nothing a run computes.
    """
    state = buffer.state_dict()
    n = len(buffer)

    def zero_tail(node) -> None:
        if isinstance(node, torch.Tensor):
            if node.ndim and node.shape[0] > n:
                node[n:] = 0
        elif isinstance(node, dict):
            for child in node.values():
                zero_tail(child)

    zero_tail(state.get("_storage", {}).get("_storage", {}))
    return state


def targets(features: np.ndarray, values, policies: np.ndarray, masks: np.ndarray) -> TensorDict:
    """Pack N rows: features (N, D), values (N,), policies (N, A), masks (N, A) -> a TensorDict [N]."""
    n = len(features)

    def rows(x, dtype):
        x = np.asarray(x, dtype=dtype)
        return torch.as_tensor(x.reshape(n, -1) if n else x.reshape(0, x.shape[-1] if x.ndim > 1 else 0))

    return TensorDict(
        {
            "features": rows(features, np.float32),
            "value": torch.as_tensor(np.asarray(values, dtype=np.float32).reshape(n)),
            "policy": rows(policies, np.float32),
            "mask": rows(masks, bool),
        },
        batch_size=[n],
    )


def legal_mask(model, s) -> np.ndarray:
    m = np.zeros(model.num_actions, dtype=bool)
    m[list(model.actions(s))] = True
    return m


def greedy_distribution(q: np.ndarray, mask: np.ndarray, tol: float = 1e-9) -> np.ndarray:
    """Uniform over the legal argmax actions of ``q`` (A,) (ties are split, not broken)."""
    qq = np.where(mask & np.isfinite(q), q, -np.inf)
    best = qq >= qq.max() - tol * max(1.0, abs(qq.max()))
    return best / best.sum()


def exact_targets(
    problem, encoder: FeatureEncoder, horizon: int | None = None, max_entries: int = 200_000
) -> tuple[TensorDict, ExactSolver]:
    """All (s, belief, togo) entries of the exact belief tree from the problem's start.

    Args:
        horizon: decisions (default ``problem.max_steps``).

    Returns:
        ``(targets [N], solver)``.

    Raises:
        ExactTooLarge: when the tree passes ``max_entries``.
    """
    H = problem.max_steps if horizon is None else horizon
    solver = ExactSolver(problem.model, problem.initial_state, problem.prior, H, max_entries=max_entries)
    feats, vals, pols, masks = [], [], [], []
    for t, s, b, v, q in solver.table():
        m = legal_mask(problem.model, s)
        feats.append(encoder(s, b, H - t))
        vals.append(v)
        pols.append(greedy_distribution(q, m))
        masks.append(m)
    return targets(np.array(feats), vals, np.array(pols), np.array(masks)), solver


def split_heldout(td: TensorDict, fraction: float, rng: np.random.Generator) -> tuple[TensorDict, TensorDict]:
    """A random ``(train, held_out)`` split; held_out has round(fraction * N) rows (at least 1 if fraction > 0)."""
    n = td.batch_size[0]
    k = 0 if fraction <= 0 else max(1, int(round(fraction * n)))
    perm = torch.as_tensor(rng.permutation(n))
    return td[perm[k:]], td[perm[:k]]


def search_targets(rows: list[dict], value_target: str = "root") -> TensorDict | None:
    """Self-play decision rows -> targets.

    Args:
        rows: dicts with ``features`` (D,), ``root_value``, ``return_to_go``, ``visits`` (A,),
            ``mask`` (A,) (see :func:`hybridsa.learn.selfplay.play_episodes`).
        value_target: "root" (the search's root value), "return" (the discounted return that
            followed) or "mix" (their mean).
    """
    if value_target not in ("root", "return", "mix"):
        raise ValueError(f"value_target must be 'root', 'return' or 'mix', got {value_target!r}")
    if not rows:
        return None
    root = np.array([r["root_value"] for r in rows])
    ret = np.array([r["return_to_go"] for r in rows])
    root = np.where(np.isfinite(root), root, ret)
    v = {"root": root, "return": ret, "mix": 0.5 * (root + ret)}[value_target]
    visits = np.array([r["visits"] for r in rows], dtype=float)
    masks = np.array([r["mask"] for r in rows])
    tot = visits.sum(axis=1, keepdims=True)
    pol = np.where(tot > 0, visits / np.maximum(tot, 1), masks / masks.sum(axis=1, keepdims=True))
    return targets(np.array([r["features"] for r in rows]), v, pol, masks)
