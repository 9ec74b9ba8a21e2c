"""The compiled simulation loop: select, expand, evaluate, back up (the Python engine's loop).

One call runs up to ``n_sims`` simulations from root node 0, one per root sample
``(root_x[i], root_theta[i])``, and returns how many it ran.  It stops early only when the
tree is full and may still grow (``count == capacity < max_nodes``): the planner then doubles
the arrays and calls again, so no simulation is ever truncated.  Past ``max_nodes`` a
simulation that leaves the tree evaluates at the frontier without expanding, as in
``hybridsa.planners.mcts``.

Why one loop.  A simulation is a walk of steps: in the tree the action comes from UCB1/PUCT,
after the leaf from the rollout policy (random or a table).  Both phases share one step site
written out here, as do the child lookup and the expansion (hybridsa/planners/compiled/tree.py
documents the layout; its helpers serve the Python side).  Calling the same code as an
``inline="always"`` helper measured 4-5x slower per step (a Tiger step: 70 ns inline against
290-380 ns through the helper, numba 0.68), so the hot path has no calls but ``uniform`` and
the θ-polynomial of HP²-MDP rows, the first read of a lazy net-table entry, and the hidden dynamics of seed Ch.6's models (a drifting θ, a
level drawn from θ; hybridsa/planners/compiled/hidden.py; other models never reach them).

Randomness is the explicit stream of hybridsa/planners/compiled/rng.py, whose state array the
planner seeds from its numpy stream at each plan call.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from hybridsa.planners.compiled.evaluators import GOAL, NET_TOGO, RANDOM, VALUE, VALUE_TOGO
from hybridsa.planners.compiled.hidden import draw_level, drift_theta
from hybridsa.planners.compiled.net import fill_entry
from hybridsa.planners.compiled.poly import poly_at
from hybridsa.planners.compiled.rng import uniform


@njit(cache=True)
def simulate(m, t, ev, s0, root_x, root_theta, n_sims, max_depth, gamma, c, puct, max_nodes, rng):
    """Run simulations; see the module docstring.

    Args:
        m: LoweredModel.arrays(); t: CompiledTree.arrays(); ev: a LoweredEvaluator tuple.
        s0: the root's observable state.
        root_x: (n,) int64 hidden indices; root_theta: (n, D) float64 parameters; n >= n_sims.
        n_sims: simulations to run at most.
        max_depth: steps per simulation (tree + leaf evaluation).
        gamma: discount; c: exploration constant; puct: PUCT with a uniform prior instead of UCB1.
        max_nodes: the node cap (a huge number for none).
        rng: the random state, (1,) uint64 (advanced in place).

    Returns:
        the number of simulations run (< n_sims only when the tree must grow).
    """
    (X, A, legal, legal_count, row_start, row_const, out_s2, out_x2, out_o, out_reward, out_done, out_cum,
     out_term_start, term_coef, term_fac_start, fac_var, fac_pow, drift_act, drift_mu, drift_noise,
     level_group) = m
    node_visits, node_state, node_obs, node_next, edge_n, edge_q, child_head, child_dense, dense, count = t
    kind, values, policy, cost, prior, net = ev
    has_prior = prior.shape[0] > 1  # a per-search PUCT prior (S, K, A) instead of the uniform one
    lazy = kind == NET_TOGO  # values (and prior) computed on first read: NaN until then
    wide_values, wide_policy = values.shape[1] > 1, policy.shape[1] > 1
    capacity = node_visits.shape[0]
    path_node = np.empty(max_depth, dtype=np.int64)
    path_slot = np.empty(max_depth, dtype=np.int64)
    path_r = np.empty(max_depth, dtype=np.float64)
    # --- hidden dynamics (seed Ch.6): a drifting θ lives in a per-simulation copy of the root sample
    drifts, leveled = drift_act.shape[0] > 0, level_group.shape[0] > 0
    theta_buf = np.empty(root_theta.shape[1], dtype=np.float64)
    z_buf = np.empty(root_theta.shape[1], dtype=np.float64)
    sims = 0
    while sims < n_sims:
        if count[0] >= capacity and count[0] < max_nodes:
            break  # a simulation may add one node: grow first
        x = root_x[sims]
        theta = root_theta[sims]
        if drifts:  # --- hidden dynamics: a fresh copy per simulation
            theta_buf[:] = theta
            theta = theta_buf
        s, node, depth, plen = s0, 0, 0, 0
        in_tree = True
        leaf, disc = 0.0, 1.0  # in the rollout phase: its discounted return so far, and the discount
        while True:
            # --- the action: tree policy, or the rollout policy past the leaf
            i = 0
            if in_tree:
                st = node_state[node]
                k = legal_count[st]
                if puct:
                    best = -np.inf
                    if has_prior:
                        sq = c * math.sqrt(node_visits[node] + 1.0)
                        col = min(max_depth - depth, prior.shape[1] - 1)
                        if lazy and math.isnan(values[st, col]):
                            fill_entry(net, values, prior, legal, legal_count, st, col)
                        for j in range(k):
                            v = edge_q[node, j] + sq * prior[st, col, j] / (1.0 + edge_n[node, j])
                            if v > best:
                                i, best = j, v
                    else:
                        sq = c * math.sqrt(node_visits[node] + 1.0) / k  # uniform prior 1/k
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
            # --- the step: sample an outcome of row (s, x, a), as the Python models do
            r = (s * X + x) * A + a
            lo, hi = row_start[r], row_start[r + 1]
            if lo == hi:  # no row: a terminal state; nothing happens and nothing follows
                if in_tree:
                    path_node[plen], path_slot[plen], path_r[plen] = node, i, 0.0
                    plen += 1
                break
            u = uniform(rng)
            o_k = hi - 1  # the last outcome absorbs round-off
            if row_const[r]:
                for j in range(lo, hi - 1):
                    if u < out_cum[j]:  # the first cumulative above u (bisect_right)
                        o_k = j
                        break
            else:
                acc = 0.0
                for j in range(lo, hi - 1):
                    acc += poly_at(out_term_start, term_coef, term_fac_start, fac_var, fac_pow, j, theta)
                    if u < acc:
                        o_k = j
                        break
            depth += 1
            s2, x2 = out_s2[o_k], out_x2[o_k]
            # --- hidden dynamics after the step (skipped when nothing follows it)
            if (drifts or leveled) and not out_done[o_k] and depth < max_depth:
                if drifts and drift_act[a]:
                    drift_theta(theta, drift_mu[s, a], drift_noise, z_buf, rng)
                if leveled and level_group[a] >= 0:
                    x2 = draw_level(theta, (level_group[a] * X + x) * X, X, rng)
            if not in_tree:  # rollout phase
                leaf += disc * out_reward[o_k]
                if out_done[o_k] or depth >= max_depth:
                    break
                disc *= gamma
                s, x = s2, x2
                continue
            path_node[plen], path_slot[plen], path_r[plen] = node, i, out_reward[o_k]
            plen += 1
            if out_done[o_k] or depth >= max_depth:
                break
            # --- the child of (node, i, o): look it up, else expand and evaluate the leaf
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
            if kind == VALUE_TOGO or lazy:
                col = min(left, values.shape[1] - 1)
                if lazy and math.isnan(values[s2, col]):
                    fill_entry(net, values, prior, legal, legal_count, s2, col)
                leaf = values[s2, col]
                break
            in_tree = False  # RANDOM / POLICY: roll out from (s2, x2) for the steps left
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
