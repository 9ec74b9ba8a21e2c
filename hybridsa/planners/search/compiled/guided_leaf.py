"""Guided search's leaf in the kernel: the node's belief, the network's value and prior, its policy-head rollout.

Guided search runs the one loop of hybridsa/planners/search/compiled/kernel.py with a :class:`LoweredGuide` as its
``guide`` argument.  The loop reads each node's PUCT prior from the tree's ``edge_prior``; when a simulation leaves
the tree, its leaf code does what the Python engine's ``NetValue`` / ``NetPrior`` plug-ins do, with the helpers here
(:func:`net_eval`, :func:`net_rollout`):

* every node carries its categorical belief ``node_belief[n] (X,)``, computed at expansion from
  the parent's by :func:`~hybridsa.planners.search.compiled.belief.categorical_update` (the Python
  engine's ``_node_belief``; an impossible observation keeps the parent's belief, as there);
* a new node's features ``(s', b', togo)`` go through the MLP once (:mod:`hybridsa.planners.search.compiled.net`): the
  value head is the leaf value and, under PUCT, the masked softmax of the policy head mixed with uniform is stored
  per edge (``edge_prior``).  ``togo`` is the steps left in the episode after the node, ``steps_left - depth``, as
  the Python engine's (Guide.start_search): the kernel passes ``max_depth - depth`` (``max_depth`` on a goal
  problem: Guide.togo) and :func:`net_eval` adds ``feats``' offset ``steps_left - max_depth`` (0 on a continuing
  or goal problem), before the memo lookup and the features;
* past the node cap a simulation evaluates at the frontier with the value head at the *parent's*
  belief, as the Python engine does;
* network outputs are memoised by ``(s', togo, b')`` (hybridsa/planners/search/compiled/net_memo.py), as
  the Python Guide memoises equal feature vectors; a hit is bitwise what the forward pass gives.

With ``rollout_steps > 0`` the leaf value is ``NetValue``'s: that many greedy policy-head steps
from the new node (the belief updated along, an impossible observation keeping it), then the value
head with the steps left.

:class:`LoweredGuide` (K outcomes of the lowered rows; the net's D inputs, H hidden units, A actions):

==============  =============  ===================================================================
field           shape          meaning
==============  =============  ===================================================================
net             tuple          ``tuple(LoweredNet)``: W1 (D, H), Wm, B, Wh (H, 1 + A), bh, relu, loc, scale
feats           tuple          ``(state_table (S, S_f), max_togo, fixed_togo, offset)``: ``LoweredFeatures``
                               and this search's steps-to-go offset ``steps_left - max_depth`` (guided.py)
memo            tuple          ``(keys, outs, used, fill)`` of net_memo.py (persists across calls)
counts          (2,) int64     ``[network evaluations, forward passes]``, advanced in place
out_p           (K,)           outcome probabilities of the lowered rows
mix             float          the uniform share of a new node's prior
rollout_steps   int            greedy policy-head steps before the value head
==============  =============  ===================================================================
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit

from hybridsa.planners.search.compiled.belief import categorical_update, row_arrays
from hybridsa.planners.search.compiled.net import build_features, net_forward
from hybridsa.planners.search.compiled.net_memo import memo_find, memo_store
from hybridsa.planners.search.compiled.rng import uniform
from hybridsa.planners.search.compiled.rows import hidden_after, row_of


class LoweredGuide(NamedTuple):
    net: tuple
    feats: tuple
    memo: tuple
    counts: np.ndarray
    out_p: np.ndarray
    mix: float
    rollout_steps: int


@njit(cache=True)
def guide_scratch(guide, X):
    """The work arrays of one kernel call: ``(feat (D,), h (H,), h2 (H,), out (1 + A,), rb (X,), rb2 (X,))``."""
    W1, Wh = guide.net[0], guide.net[3]
    return (
        np.empty(W1.shape[0]),
        np.empty(W1.shape[1]),
        np.empty(W1.shape[1]),
        np.empty(Wh.shape[1]),
        np.empty(X),
        np.empty(X),
    )


@njit(cache=True)
def net_eval(net, feats, memo, counts, s, b, togo, feat, h, h2, out):
    """The network's outputs at ``(s, b, togo + offset)`` into ``out (1 + A,)``: from the memo, else one
    forward pass (then memoised); counts ``[evaluations, forward passes]``.  ``togo`` is the kernel's search
    steps left (``max_depth - depth``), ``offset = feats[3]`` the steps the episode goes on past the search
    (the memo is keyed by the sum: the net's input)."""
    W1, Wm, B, Wh, bh, relu, _, _ = net
    memo_keys, memo_outs, memo_used, memo_fill = memo
    togo = togo + feats[3]
    counts[0] += 1
    slot, hit = memo_find(memo_keys, memo_used, s, togo, b)
    if hit:
        for j in range(out.shape[0]):
            out[j] = memo_outs[slot, j]
        return
    build_features(feats[0], feats[1], s, b, togo, feat)
    net_forward(W1, Wm, B, Wh, bh, relu, feat, h, h2, out)
    counts[1] += 1
    memo_store(memo_keys, memo_outs, memo_used, memo_fill, slot, s, togo, b, out)


@njit(cache=True)
def net_rollout(guide, scratch, m, bel, s2, x2, togo, depth, max_depth, gamma, rng):
    """``NetValue``'s leaf with ``rollout_steps > 0``: greedy policy-head steps from ``(s2, x2)`` with the belief
    ``bel (X,)`` updated along, then the value head with the steps left (the kernel has just evaluated the net at
    the new node into ``scratch``'s ``out``).  ``m`` is the ModelArrays (a rare call: ``rollout_steps > 0``)."""
    feat, h, h2, out, rb, rb2 = scratch
    X, A, legal, legal_count, row_start, out_s2, out_x2, out_o = (
        m.X,
        m.A,
        m.legal,
        m.legal_count,
        m.row_start,
        m.out_s2,
        m.out_x2,
        m.out_o,
    )
    out_cum, out_reward, out_done = m.out_cum, m.out_reward, m.out_done
    row_base, row_bit, out_x_and = m.row_base, m.row_bit, m.out_x_and
    rows = row_arrays(row_start, row_base, row_bit, out_s2, out_x2, out_x_and, out_o)  # the belief update's arrays
    net, feats, memo, counts = guide.net, guide.feats, guide.memo, guide.counts
    loc, scale = net[6], net[7]
    fixed = feats[2]
    # --- NetValue's rollout: greedy policy-head actions, the belief updated along, then the value head
    for j in range(X):
        rb[j] = bel[j]
    rs, rx, value, disc = s2, x2, 0.0, 1.0
    steps = min(guide.rollout_steps, max_depth - depth)
    ended = False
    for kk in range(steps):
        if kk > 0:
            net_eval(net, feats, memo, counts, rs, rb, togo if fixed else togo - kk, feat, h, h2, out)
        kr = legal_count[rs]
        ra, zbest = legal[rs, 0], -np.inf
        for j in range(kr):  # argmax of the masked softmax = of the legal logits (first on ties)
            z = out[1 + legal[rs, j]]
            if z > zbest:
                ra, zbest = legal[rs, j], z
        r = row_of(row_base, row_bit, X, A, rs, rx, ra)
        lo, hi = row_start[r], row_start[r + 1]
        if lo == hi:  # a terminal state: nothing follows
            ended = True
            break
        u = uniform(rng)
        o_k = hi - 1  # constant rows (guided_refusal): the first cumulative above u
        for j in range(lo, hi - 1):
            if u < out_cum[j]:
                o_k = j
                break
        value += disc * out_reward[o_k]
        disc *= gamma
        if out_done[o_k]:
            ended = True
            break
        if categorical_update(X, A, rows, guide.out_p, rb, rs, ra, out_s2[o_k], out_o[o_k], rb2):
            for j in range(X):
                rb[j] = rb2[j]
        rs, rx = out_s2[o_k], hidden_after(out_x_and, out_x2, rx, o_k)
    if not ended and max_depth - depth - steps > 0:
        net_eval(net, feats, memo, counts, rs, rb, togo if fixed else togo - steps, feat, h, h2, out)
        value += disc * (out[0] * scale + loc)
    return value
