"""The compiled loop of one robot's bid search (seed Ch.7 §5.2): kernel.simulate plus θ-expected rewards.

The bidding system's search model (:class:`hybridsa.planners.bidding.BonusModel`) rewards a step
with ``(1 - α) Σ_s' T_θ(s, a, s') r(s, a, s')`` (the θ-conditional expected reward), plus the
variance bonus ``α (var(θ|h) - E[var(θ|h, a, s')])`` of a human action, plus at the horizon
``Σ_s' T_θ(s, a, s') V_i(s')``.  The first and last are polynomials in the root-sampled θ, which
:func:`hybridsa.planners.compiled.kernel.simulate` (a constant reward per outcome) cannot
express.  This kernel is that loop with one change at the step site: with ``expected`` the reward
of row ``r`` is ``row_bonus[r] + Σ_k P_θ(k) out_reward[k]`` over the row's outcomes, else
``row_bonus[r] + out_reward[k]`` of the sampled outcome (``expected_rewards=False``).
``out_reward[k]`` holds the outcome's ``(1 - α) r``, the bonus is per row (it depends on the
search state and the action only).  A row at the horizon (``row_horizon``) adds the horizon value
``Σ_k P_θ(k) out_v[k]`` (or ``out_v`` of the sampled k) with ``out_v[k] = V_i(s'_k)``, as
BonusModel.step does: only when the *sampled* outcome is not final (``out_gate``), so a sampled
goal drops the other outcomes' values too (that is the Python reference's estimator, kept here
so the two back ends agree).

It is a separate function, not a flag of ``simulate``, so the hot loop of every other model stays
as it is; kernel.py's docstring explains why the step site is written out in one loop.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from hybridsa.planners.compiled.evaluators import GOAL, RANDOM, VALUE
from hybridsa.planners.compiled.poly import poly_at
from hybridsa.planners.compiled.rng import uniform


@njit(cache=True)
def simulate_bid(m, t, ev, s0, root_x, root_theta, n_sims, max_depth, gamma, c, puct, max_nodes, rng):
    """Run simulations (the signature of kernel.simulate).

    Args:
        m: ``LoweredModel.arrays() + (row_bonus (R,) float64, row_horizon (R,) bool, out_v (K,) float64,
            out_gate (K,) bool, expected bool)``; the rest as simulate.

    Returns:
        the number of simulations run (< n_sims only when the tree must grow).
    """
    (X, A, legal, legal_count, row_start, row_const, out_s2, out_x2, out_o, out_reward, out_done, out_cum,
     out_term_start, term_coef, term_fac_start, fac_var, fac_pow,
     _drift_act, _drift_mu, _drift_noise, _level_group,  # the Ch.6 fields: a bid search has no drift
     row_bonus, row_horizon, out_v, out_gate, expected) = m
    node_visits, node_state, node_obs, node_next, edge_n, edge_q, child_head, child_dense, dense, count = t
    kind, values, policy, cost = ev[0], ev[1], ev[2], ev[3]
    wide_values, wide_policy = values.shape[1] > 1, policy.shape[1] > 1
    capacity = node_visits.shape[0]
    path_node = np.empty(max_depth, dtype=np.int64)
    path_slot = np.empty(max_depth, dtype=np.int64)
    path_r = np.empty(max_depth, dtype=np.float64)
    sims = 0
    while sims < n_sims:
        if count[0] >= capacity and count[0] < max_nodes:
            break  # a simulation may add one node: grow first
        x = root_x[sims]
        theta = root_theta[sims]
        s, node, depth, plen = s0, 0, 0, 0
        in_tree = True
        leaf, disc = 0.0, 1.0
        while True:
            i = 0
            if in_tree:
                st = node_state[node]
                k = legal_count[st]
                if puct:
                    sq = c * math.sqrt(node_visits[node] + 1.0) / k
                    best = -np.inf
                    for j in range(k):
                        v = edge_q[node, j] + sq / (1.0 + edge_n[node, j])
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
            elif kind == RANDOM:
                a = legal[s, int(uniform(rng) * legal_count[s])]
            else:
                a = policy[s, x if wide_policy else 0]
            r = (s * X + x) * A + a
            lo, hi = row_start[r], row_start[r + 1]
            if lo == hi:
                if in_tree:
                    path_node[plen], path_slot[plen], path_r[plen] = node, i, 0.0
                    plen += 1
                break
            u = uniform(rng)
            o_k = hi - 1
            rew = row_bonus[r]
            ev_v = 0.0  # the horizon value: Σ_k P_θ(k) out_v[k] (expected) or out_v of the sampled k
            if row_const[r]:
                for j in range(lo, hi - 1):
                    if u < out_cum[j]:
                        o_k = j
                        break
                if expected:
                    prev = 0.0
                    for j in range(lo, hi):
                        pj = out_cum[j] - prev
                        rew += pj * out_reward[j]
                        ev_v += pj * out_v[j]
                        prev = out_cum[j]
            else:
                acc = 0.0
                found = False
                for j in range(lo, hi):
                    p = poly_at(out_term_start, term_coef, term_fac_start, fac_var, fac_pow, j, theta)
                    acc += p
                    if not found and (j == hi - 1 or u < acc):
                        o_k = j
                        found = True
                        if not expected:
                            break
                    if expected:
                        rew += p * out_reward[j]
                        ev_v += p * out_v[j]
            if not expected:
                rew += out_reward[o_k]
                ev_v = out_v[o_k]
            if row_horizon[r] and out_gate[o_k]:  # BonusModel adds V only when the sampled s' is not final
                rew += ev_v
            depth += 1
            s2, x2 = out_s2[o_k], out_x2[o_k]
            if not in_tree:
                leaf += disc * rew
                if out_done[o_k] or depth >= max_depth:
                    break
                disc *= gamma
                s, x = s2, x2
                continue
            path_node[plen], path_slot[plen], path_r[plen] = node, i, rew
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
            if count[0] < max_nodes:
                n_new = count[0]
                count[0] = n_new + 1
                node_state[n_new], node_obs[n_new] = s2, o
                node_next[n_new] = child_head[node, i]
                child_head[node, i] = n_new
                if dense:
                    child_dense[node, i, o] = n_new
            left = max_depth - depth
            if kind == VALUE:
                leaf = values[s2, x2 if wide_values else 0]
                break
            if kind == GOAL:
                leaf = -cost * min(values[s2, 0], left)
                break
            in_tree = False
            s, x = s2, x2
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
