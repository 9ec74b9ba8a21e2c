"""The compiled loop of guided search: the network's value at new leaves, its policy as PUCT prior.

It is :func:`hybridsa.planners.compiled.kernel.simulate` with three changes, kept in its own
function so the unguided loop stays as it is:

* every node carries its categorical belief ``node_belief[n] (X,)``, computed at expansion from
  the parent's by :func:`~hybridsa.planners.compiled.belief.categorical_update` (the Python
  engine's ``_node_belief``; an impossible observation keeps the parent's belief, as there);
* a new node's features ``(s', b', togo = max_depth - depth)`` (``max_depth`` on a goal problem: Guide.togo) go through the MLP once
  (:mod:`hybridsa.planners.compiled.net`): the value head is the leaf value (``NetValue``) and,
  under PUCT, the masked softmax of the policy head mixed with uniform is stored per edge
  (``NetPrior``), as the Python engine asks the prior and the evaluator about the same node;
* past the node cap a simulation evaluates at the frontier with the value head at the *parent's*
  belief, as the Python engine does;
* network outputs are memoised by ``(s', togo, b')`` (hybridsa/planners/compiled/net_memo.py), as
  the Python Guide memoises equal feature vectors; a hit is bitwise what the forward pass gives.

With ``rollout_steps > 0`` the leaf value is ``NetValue``'s: that many greedy policy-head steps
from the new node (the belief updated along, an impossible observation keeping it), then the value
head with the steps left.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from hybridsa.planners.compiled.belief import categorical_update
from hybridsa.planners.compiled.net import build_features, masked_prior, net_forward
from hybridsa.planners.compiled.net_memo import memo_find, memo_store
from hybridsa.planners.compiled.rng import uniform


@njit(cache=True)
def net_eval(net, feats, memo, counts, s, b, togo, feat, h, h2, out):
    """The network's outputs at ``(s, b, togo)`` into ``out (1 + A,)``: from the memo, else one
    forward pass (then memoised); counts ``[evaluations, forward passes]``."""
    W1, Wm, B, Wh, bh, relu, _, _ = net
    memo_keys, memo_outs, memo_used, memo_fill = memo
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
def simulate_guided(m, out_p, t, node_belief, edge_prior, net, feats, s0, root_x, n_sims, max_depth, gamma, c,
                    puct, mix, max_nodes, rng, memo, counts, rollout_steps):
    """Run guided simulations; returns how many ran (< n_sims only when the tree must grow).

    Args:
        m: LoweredModel.arrays() of a categorical model; out_p: (K,) outcome probabilities.
        t: CompiledTree.arrays(); node_belief: (N, X); edge_prior: (N, A) (read under PUCT).
        net: ``tuple(LoweredNet)``; feats: ``tuple(LoweredFeatures)``.
        s0, root_x (n,) int64, n_sims, max_depth, gamma, c, max_nodes, rng: as ``simulate``.
        puct: PUCT with ``edge_prior`` (else UCB1); mix: uniform share of a new node's prior.
        memo: ``(keys, outs, used, fill)`` of hybridsa/planners/compiled/net_memo.py (persists across calls).
        counts: (2,) int64 ``[network evaluations, forward passes]`` (the rest were memo hits), advanced
            in place.
        rollout_steps: greedy policy-head steps from the new node before the value head (``NetValue``).
    """
    # Constant rows only (categorical hidden index): the θ-polynomial fields are not read.
    (X, A, legal, legal_count, row_start, _const, out_s2, out_x2, out_o, out_reward, out_done, out_cum,
     _term_start, _coef, _fac_start, _fac_var, _fac_pow, _drift_act, _drift_mu, _drift_noise, _level_group) = m
    node_visits, node_state, node_obs, node_next, edge_n, edge_q, child_head, child_dense, dense, count = t
    W1, Wh, loc, scale = net[0], net[3], net[6], net[7]
    capacity = node_visits.shape[0]
    path_node = np.empty(max_depth, dtype=np.int64)
    path_slot = np.empty(max_depth, dtype=np.int64)
    path_r = np.empty(max_depth, dtype=np.float64)
    feat = np.empty(W1.shape[0])
    h, h2 = np.empty(W1.shape[1]), np.empty(W1.shape[1])
    out = np.empty(Wh.shape[1])
    rb, rb2 = np.empty(X), np.empty(X)  # the belief along a policy-head rollout
    sims = 0
    while sims < n_sims:
        if count[0] >= capacity and count[0] < max_nodes:
            break  # a simulation may add one node: grow first
        x = root_x[sims]
        s, node, depth, plen = s0, 0, 0, 0
        leaf = 0.0
        while True:
            st = node_state[node]
            k = legal_count[st]
            i = 0
            if puct:
                sq = c * math.sqrt(node_visits[node] + 1.0)
                best = -np.inf
                for j in range(k):
                    v = edge_q[node, j] + sq * edge_prior[node, j] / (1.0 + edge_n[node, j])
                    if v > best:
                        i, best = j, v
            else:
                i = -1
                for j in range(k):
                    if edge_n[node, j] == 0:
                        i = j
                        break
                if i < 0:
                    k2 = c * c * math.log(node_visits[node])
                    best = -np.inf
                    for j in range(k):
                        v = edge_q[node, j] + math.sqrt(k2 / edge_n[node, j])
                        if v > best:
                            i, best = j, v
            a = legal[st, i]
            r = (s * X + x) * A + a
            lo, hi = row_start[r], row_start[r + 1]
            if lo == hi:  # no row: a terminal state
                path_node[plen], path_slot[plen], path_r[plen] = node, i, 0.0
                plen += 1
                break
            u = uniform(rng)
            o_k = hi - 1
            for j in range(lo, hi - 1):
                if u < out_cum[j]:
                    o_k = j
                    break
            depth += 1
            s2, x2 = out_s2[o_k], out_x2[o_k]
            path_node[plen], path_slot[plen], path_r[plen] = node, i, out_reward[o_k]
            plen += 1
            if out_done[o_k] or depth >= max_depth:
                break
            o = out_o[o_k]
            if dense:
                child = child_dense[node, i, o]
            else:
                child = child_head[node, i]
                while child >= 0 and node_obs[child] != o:
                    child = node_next[child]
            if child >= 0:
                node, s, x = child, s2, x2
                continue
            fixed = feats[2]  # a goal problem's net: the root's steps to go everywhere (Guide.togo)
            togo = max_depth if fixed else max_depth - depth
            expanded = count[0] < max_nodes
            n_new = count[0]
            if expanded:
                count[0] = n_new + 1
                node_state[n_new], node_obs[n_new] = s2, o
                node_next[n_new] = child_head[node, i]
                child_head[node, i] = n_new
                if dense:
                    child_dense[node, i, o] = n_new
                categorical_update(X, A, row_start, out_s2, out_x2, out_o, out_p, node_belief[node], s, a, s2, o,
                                   node_belief[n_new])
                bel = node_belief[n_new]
            else:  # the node cap: the value head at the frontier node's belief
                bel = node_belief[node]
            # --- the network at (s2, bel, togo): the prior of the new node and the leaf value
            net_eval(net, feats, memo, counts, s2, bel, togo, feat, h, h2, out)
            if expanded and puct:
                masked_prior(out, legal[s2], legal_count[s2], mix, edge_prior[n_new])
            if rollout_steps == 0:
                leaf = out[0] * scale + loc
                break
            # --- NetValue's rollout: greedy policy-head actions, the belief updated along, then the value head
            for j in range(X):
                rb[j] = bel[j]
            rs, rx, leaf, disc = s2, x2, 0.0, 1.0
            steps = min(rollout_steps, max_depth - depth)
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
                r = (rs * X + rx) * A + ra
                lo, hi = row_start[r], row_start[r + 1]
                if lo == hi:  # a terminal state: nothing follows
                    ended = True
                    break
                u = uniform(rng)
                o_k = hi - 1
                for j in range(lo, hi - 1):
                    if u < out_cum[j]:
                        o_k = j
                        break
                leaf += disc * out_reward[o_k]
                disc *= gamma
                if out_done[o_k]:
                    ended = True
                    break
                if categorical_update(X, A, row_start, out_s2, out_x2, out_o, out_p, rb, rs, ra, out_s2[o_k],
                                      out_o[o_k], rb2):
                    for j in range(X):
                        rb[j] = rb2[j]
                rs, rx = out_s2[o_k], out_x2[o_k]
            if not ended and max_depth - depth - steps > 0:
                net_eval(net, feats, memo, counts, rs, rb, togo if fixed else togo - steps, feat, h, h2, out)
                leaf += disc * (out[0] * scale + loc)
            break
        g = leaf
        for d in range(plen - 1, -1, -1):
            nd, j = path_node[d], path_slot[d]
            g = path_r[d] + gamma * g
            node_visits[nd] += 1
            n = edge_n[nd, j] + 1
            edge_n[nd, j] = n
            edge_q[nd, j] += (g - edge_q[nd, j]) / n
        sims += 1
    return sims
