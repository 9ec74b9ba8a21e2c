"""The one compiled search loop: select, step, expand, evaluate, back up (the Python engine's loop).

One call runs up to ``n_sims`` simulations from root node 0, one per root sample
``(root_x[i], root_theta[i])``, or each drawn from the belief's mixture table ``root`` (root.py), and returns how many
it ran.  It stops early only when the
tree is full and may still grow (``count == capacity < max_nodes``): the planner then doubles
the arrays and calls again, so no simulation is ever truncated.  Past ``max_nodes`` a
simulation that leaves the tree evaluates at the frontier without expanding, as in
``hybridsa.planners.search.mcts``.

Every compiled search runs this loop: plain search (any leaf evaluator), guided search (the network at each node's
belief) and a robot's bid search (θ-expected rewards).  The last two pass one argument more, and numba's dispatch on
its type does the rest: ``guide`` (guided search's :class:`~.guided_leaf.LoweredGuide`), ``bonus`` (the bid
search's :class:`~.bid.RowBonus`) and ``know`` (a domain's legal and preferred actions,
:class:`~hybridsa.models.knowledge.LoweredKnowledge`) are None for every other search, and numba drops the branches
of a None argument (``if guide is not None:``) before it compiles, so the plain loop carries none of them, and no
loop is written twice:

==============  ===========================  ==========================================================================
place           how often                    the choice
==============  ===========================  ==========================================================================
selection       every tree step              UCB1; PUCT with the node's own prior ``t.edge_prior`` (``guide``), the
                                             evaluator's per-search table ``ev.prior`` (a lazy net table fills its entry
                                             on first read) or uniform; with ``know`` POMCP's UCB (below)
the step        every step (tree, rollout)   the sampled outcome's reward; with ``bonus`` also the row's bonus and
                                             θ-expected reward, in the same sums
the leaf        once per simulation that     the network at the new node's belief (``guide``, guided_leaf.py), or
                leaves the tree              ``ev.kind``'s (evaluators.py): a table value, or a rollout with the
                                             evaluator's policy (RANDOM with ``know``: the knowledge's, below)
==============  ===========================  ==========================================================================

Knowledge (``know``, Silver & Veness's levels; hybridsa/models/knowledge.py).  Each simulation copies the root's
counters and updates them after every step from the sparse table of (action, observation id); the domain's rule
(``action_levels``, numba's overload for the rule's type) gives each action's level from the state and counters:

* at a node's expansion: an illegal slot gets q = -inf (never selected); a preferred one n = prior count and q =
  prior value (tree level "preferred");
* selection is POMCP's UCB (mcts.cpp ``GreedyUCB``): an unvisited legal slot first (its bonus is infinite), else
  argmax ``q + c sqrt(ln(N + 1) / n)``.  ``ln(N + 1)``, not the plain loop's ``ln N``: with prior counts a node's
  slots can all have n > 0 while N = 0, and ln 0 is undefined;
* a RANDOM rollout draws uniformly from the preferred actions (rollout level "preferred"), else the legal ones.

Selection, the step, the leaf and the backup are written out here once; what is called is the network's forward
pass and memo, the belief update, a policy-head rollout, a lazy table entry :func:`~.net.fill_entry` and the seed
Ch.6 hidden dynamics.  Why (docs/compiled.md,
"One loop"; measured on this loop against the three loops it replaced, ``benchmarks/speed/kernel_ab.py``):

* a "site" NamedTuple whose class picks its hooks through ``numba.extending.overload`` gave one loop per site, but
  hooks that received the model, tree or evaluator NamedTuple ran 2-5x slower, and even ``inline="always"`` helpers
  that receive plain arrays ran at 0.7-0.75x (Tiger at depth 1 and 20): numba increments and decrements the
  reference count of every array argument of an inlined call, and in this loop its pruning pass does not remove them;
* a jitted function passed as an argument is not cached by numba (every process would compile the loop anew);
* data flags read at run time (the second version) cost the plain loop 5-9 % and guided search 16-24 % (a noisy
  cross-process A/B).  ``benchmarks/speed/kernel_ab.py`` times this loop against the three it replaced in one process.

numba's cache keys the compiled loop on this file alone: after editing a helper in another file, clear
``__pycache__`` (or touch this file) so that the loop is compiled again.

Randomness is the explicit stream of hybridsa/planners/search/compiled/rng.py, whose state array the
planner seeds from its numpy stream at each plan call.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from hybridsa.models.knowledge import action_levels
from hybridsa.models.outcome_poly import poly_at
from hybridsa.planners.search.compiled.belief import categorical_update, row_arrays
from hybridsa.planners.search.compiled.evaluators import (
    GOAL,
    NET_TOGO,
    RANDOM,
    THETA_VALUE,
    VALUE,
    VALUE_TOGO,
    grid_value,
)
from hybridsa.planners.search.compiled.guided_leaf import guide_scratch, net_eval, net_rollout
from hybridsa.planners.search.compiled.hidden import draw_level, drift_theta
from hybridsa.planners.search.compiled.net import fill_entry, masked_prior
from hybridsa.planners.search.compiled.rng import uniform
from hybridsa.planners.search.compiled.root import draw_root
from hybridsa.planners.search.compiled.rows import hidden_after, row_of


@njit(cache=True)
def simulate(
    m, t, ev, bonus, guide, root, know, s0, root_x, root_theta, n_sims, max_depth, gamma, c, puct, max_nodes, rng
):
    """Run simulations; see the module docstring.

    Args:
        m: :class:`~hybridsa.models.lowered.ModelArrays`; t: :class:`~hybridsa.planners.search.compiled.tree.TreeArrays`;
        ev: a :class:`~hybridsa.planners.search.compiled.evaluators.LoweredEvaluator`.
        bonus: a robot's bid search: its :class:`~hybridsa.planners.search.compiled.bid.RowBonus`; else None.
        guide: guided search: its :class:`~hybridsa.planners.search.compiled.guided_leaf.LoweredGuide` (the node's prior
            ``t.edge_prior`` and the network at the leaf); else None.  numba compiles one loop per combination and
            drops the code of a None argument (module docstring).
        root: the belief's :class:`~hybridsa.beliefs.mixture_table.MixtureTable`: each simulation draws its θ or its
            hidden index from it (root.py), and ``root_x`` is empty; else None.
        know: a domain's legal and preferred actions, :class:`~hybridsa.models.knowledge.LoweredKnowledge` (UCB1
            only; the module docstring); else None.
        s0: the root's observable state.
        root_x: (n,) int64 hidden indices; root_theta: (n, D) float64 parameters; n >= n_sims (n = 0 with
            ``root``, whose ``root_theta`` still gives D).
        n_sims: simulations to run at most.
        max_depth: steps per simulation (tree + leaf evaluation).
        gamma: discount; c: exploration constant; puct: PUCT instead of UCB1.
        max_nodes: the node cap (a huge number for none).
        rng: the random state, (1,) uint64 (advanced in place).

    Returns:
        the number of simulations run (< n_sims only when the tree must grow).
    """
    # Fields are read into locals once: helpers take arrays (a NamedTuple handed to a helper at every step measured
    # 2-5x slower here: numba's reference counts of its arrays are not pruned in this loop).
    (
        X,
        A,
        legal,
        legal_count,
        row_start,
        row_const,
        out_s2,
        out_x2,
        out_o,
        out_reward,
        out_done,
        out_cum,
        out_term_start,
        term_coef,
        term_fac_start,
        fac_var,
        fac_pow,
        drift_act,
        drift_mu,
        drift_noise,
        level_group,
        row_base,
        row_bit,
        out_x_and,
    ) = m
    (
        node_visits,
        node_state,
        node_obs,
        node_next,
        edge_n,
        edge_q,
        child_head,
        child_dense,
        dense,
        count,
        node_belief,
        edge_prior,
    ) = t
    kind, values, policy, cost, prior, net = ev
    has_prior = prior.shape[0] > 1  # a per-search PUCT prior table (S, K, A) instead of the uniform one
    lazy = kind == NET_TOGO  # values (and prior) computed on first read: NaN until then
    wide_values, wide_policy = values.shape[1] > 1, policy.shape[1] > 1
    capacity = node_visits.shape[0]
    path_node = np.empty(max_depth, dtype=np.int64)
    path_slot = np.empty(max_depth, dtype=np.int64)
    path_r = np.empty(max_depth, dtype=np.float64)
    # The optional arguments' fields are read once too (numba drops these lines for a None argument).
    if bonus is not None:
        row_bonus, row_horizon, out_v, out_gate, expected = bonus
    if root is not None:
        r_kind, r_cum, r_seg, r_var, r_width, r_deg, r_comp, r_points = root
    if know is not None:
        k_rule, k_data, k_start, k_index, k_keep, k_add, k_root, k_count, k_value, k_tree, k_roll = know
        k_z = (k_start.shape[0] - 1) // A  # observation ids per action in the update table
        kc = np.empty_like(k_root)  # this simulation's counters
        lv = np.zeros(A, dtype=np.int64)  # the rule's levels of every action
    if guide is not None:
        g_net, g_feats, g_memo, g_counts, g_out_p, g_mix, g_rollout = guide
        g_loc, g_scale, g_fixed = g_net[6], g_net[7], g_feats[2]
        scratch = guide_scratch(guide, X)
        node_rows = row_arrays(row_start, row_base, row_bit, out_s2, out_x2, out_x_and, out_o)
        g_feat, g_h, g_h2, g_out = scratch[0], scratch[1], scratch[2], scratch[3]
    # --- hidden dynamics (seed Ch.6): a drifting θ lives in a per-simulation copy of the root sample
    drifts, leveled = drift_act.shape[0] > 0, level_group.shape[0] > 0
    theta_buf = np.empty(root_theta.shape[1], dtype=np.float64)
    z_buf = np.empty(root_theta.shape[1], dtype=np.float64)
    sims = 0
    while sims < n_sims:
        if count[0] >= capacity and count[0] < max_nodes:
            break  # a simulation may add one node: grow first
        if root is not None:  # --- one draw of the belief per simulation (root.py)
            x = draw_root(r_kind, r_cum, r_seg, r_var, r_width, r_deg, r_comp, r_points, theta_buf, rng)
            theta = theta_buf
        else:
            x = root_x[sims]
            theta = root_theta[sims]
            if drifts:  # --- hidden dynamics: a fresh copy per simulation
                theta_buf[:] = theta
                theta = theta_buf
        s, node, depth, plen = s0, 0, 0, 0
        if know is not None:
            kc[:] = k_root
        in_tree = True
        leaf, disc = 0.0, 1.0  # in the rollout phase: its discounted return so far, and the discount
        while True:
            # --- the action: the tree policy, or the evaluator's rollout policy past the leaf
            i = 0
            if guide is not None or in_tree:  # guided search never leaves the tree (numba drops the test)
                st = node_state[node]
                k = legal_count[st]
                if puct:
                    # PUCT: q + c sqrt(N + 1) p / (1 + n), p the node's own prior (guided), the evaluator's table or
                    # uniform; the uniform 1/k is folded into sq (sq / k, then p = 1: as the Python engine rounds)
                    sq = c * math.sqrt(node_visits[node] + 1.0)
                    best = -np.inf
                    if guide is not None:
                        for j in range(k):
                            v = edge_q[node, j] + sq * edge_prior[node, j] / (1.0 + edge_n[node, j])
                            if v > best:
                                i, best = j, v
                    else:
                        col = 0
                        if has_prior:
                            col = min(max_depth - depth, prior.shape[1] - 1)
                            if lazy and math.isnan(values[st, col]):
                                fill_entry(net, values, prior, legal, legal_count, st, col)
                        else:
                            sq /= k
                        for j in range(k):
                            pj = prior[st, col, j] if has_prior else 1.0
                            v = edge_q[node, j] + sq * pj / (1.0 + edge_n[node, j])
                            if v > best:
                                i, best = j, v
                elif know is not None:  # POMCP's UCB: an unvisited legal slot first, else q + c sqrt(ln(N+1) / n)
                    i = -1
                    k2 = c * c * math.log(node_visits[node] + 1.0)
                    best = -np.inf
                    for j in range(k):
                        q = edge_q[node, j]
                        if q == -np.inf:  # illegal here (knowledge)
                            continue
                        nj = edge_n[node, j]
                        if nj == 0:
                            i = j
                            break
                        v = q + math.sqrt(k2 / nj)
                        if v > best:
                            i, best = j, v
                    i = max(i, 0)  # no legal slot (a rule that allows nothing): the first
                else:  # UCB1: an unvisited slot first, else q + c sqrt(ln N / n)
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
                if know is not None and k_roll > 0:  # the knowledge's rollout: preferred, else legal, uniformly
                    n_ok = action_levels(k_rule, s, kc, k_data, lv)  # the preferred ones
                    want = 2
                    if n_ok == 0 or k_roll == 1:
                        want, n_ok = 1, 0
                        for b in range(A):
                            if lv[b] >= 1:
                                n_ok += 1
                    pick = int(uniform(rng) * n_ok)
                    a = legal[s, int(uniform(rng) * legal_count[s])] if n_ok == 0 else 0  # none: the model's
                    for b in range(A):
                        if lv[b] >= want:
                            if pick == 0:
                                a = b
                                break
                            pick -= 1
                else:
                    a = legal[s, int(uniform(rng) * legal_count[s])]
            else:
                a = policy[s, x if wide_policy else 0]
            # --- the step: an outcome of row (s, x, a) and its reward
            r = row_of(row_base, row_bit, X, A, s, x, a)
            lo, hi = row_start[r], row_start[r + 1]
            if lo == hi:  # no row: a terminal state; nothing happens and nothing follows
                if in_tree:
                    path_node[plen], path_slot[plen], path_r[plen] = node, i, 0.0
                    plen += 1
                break
            # The outcome: the first cumulative above u (bisect_right) of a constant row, else of the running sum
            # of the θ-polynomials; the last outcome absorbs round-off.
            u = uniform(rng)
            o_k = hi - 1
            if bonus is not None:
                # A robot's bid search (bid.py, RowBonus): the row's bonus, plus the θ-expected reward (or the
                # sampled outcome's, without ``expected``) and at the horizon the expected value, summed in the
                # sampling loops; BonusModel adds the horizon value only when the sampled s' is not final.
                rew = row_bonus[r]
                ev_v = 0.0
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
                            o_k, found = j, True
                            if not expected:
                                break
                        if expected:
                            rew += p * out_reward[j]
                            ev_v += p * out_v[j]
                if not expected:
                    rew += out_reward[o_k]
                    ev_v = out_v[o_k]
                if row_horizon[r] and out_gate[o_k]:
                    rew += ev_v
            else:
                if row_const[r]:
                    for j in range(lo, hi - 1):
                        if u < out_cum[j]:
                            o_k = j
                            break
                else:
                    acc = 0.0
                    for j in range(lo, hi - 1):
                        acc += poly_at(out_term_start, term_coef, term_fac_start, fac_var, fac_pow, j, theta)
                        if u < acc:
                            o_k = j
                            break
                rew = out_reward[o_k]
            depth += 1
            s2, x2 = out_s2[o_k], hidden_after(out_x_and, out_x2, x, o_k)
            if know is not None:  # --- the counters after (a, o)
                kr = a * k_z + out_o[o_k]
                for e in range(k_start[kr], k_start[kr + 1]):
                    ki = k_index[e]
                    kc[ki] = k_keep[e] * kc[ki] + k_add[e]
            # --- hidden dynamics after the step (skipped when nothing follows it)
            if guide is None and (drifts or leveled) and not out_done[o_k] and depth < max_depth:
                if drifts and drift_act[a]:
                    drift_theta(theta, drift_mu[s, a], drift_noise, z_buf, rng)
                if leveled and level_group[a] >= 0:
                    x2 = draw_level(theta, (level_group[a] * X + x) * X, X, rng)
            if guide is None and not in_tree:  # rollout phase (never in guided search)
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
            expanded = count[0] < max_nodes
            n_new = count[0]
            if expanded:
                count[0] = n_new + 1
                node_state[n_new], node_obs[n_new] = s2, o
                node_next[n_new] = child_head[node, i]
                child_head[node, i] = n_new
                if dense:
                    child_dense[node, i, o] = n_new
                if know is not None and k_tree > 0:  # --- the knowledge's prior on the new node's slots
                    action_levels(k_rule, s2, kc, k_data, lv)
                    for j in range(legal_count[s2]):
                        lj = lv[legal[s2, j]]
                        if lj == 0:
                            edge_q[n_new, j] = -np.inf
                        elif lj == 2 and k_tree == 2:
                            edge_n[n_new, j], edge_q[n_new, j] = k_count, k_value
            # --- the leaf: the network's (guided), a rollout (RANDOM, POLICY), or a table value
            if guide is not None:  # guided search (guided_leaf.py): the new node's belief, the net's prior and value
                togo = max_depth if g_fixed else max_depth - depth  # fixed: a goal problem's net (Guide.togo)
                if expanded:
                    categorical_update(X, A, node_rows, g_out_p, node_belief[node], s, a, s2, o, node_belief[n_new])
                    bel = node_belief[n_new]
                else:  # the node cap: the value head at the frontier node's belief
                    bel = node_belief[node]
                net_eval(g_net, g_feats, g_memo, g_counts, s2, bel, togo, g_feat, g_h, g_h2, g_out)
                if expanded and puct:
                    masked_prior(g_out, legal[s2], legal_count[s2], g_mix, edge_prior[n_new])
                if g_rollout == 0:
                    leaf = g_out[0] * g_scale + g_loc
                else:
                    leaf = net_rollout(guide, scratch, m, bel, s2, x2, togo, depth, max_depth, gamma, rng)
                break
            left = max_depth - depth
            if kind == THETA_VALUE:  # V*_θ of this simulation's θ (theta_leaf.py)
                leaf = grid_value(values, s2, theta)
                break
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
        g = leaf  # --- the backup: g = r + γ g from the leaf; visit counts and running means of every edge
        for d in range(plen - 1, -1, -1):
            nd, j = path_node[d], path_slot[d]
            g = path_r[d] + gamma * g
            node_visits[nd] += 1
            n = edge_n[nd, j] + 1
            edge_n[nd, j] = n
            edge_q[nd, j] += (g - edge_q[nd, j]) / n
        sims += 1
    return sims
