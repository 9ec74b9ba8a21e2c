"""Tree policies: which action edge a simulation takes at a node.

A selection function has the signature ``select(n, q, visits, prior, c) -> index`` where ``n``
(k,) are the edge visits, ``q`` (k,) the edge values, ``visits`` the node's visits, ``prior`` (k,)
the PUCT prior (None for UCB1) and ``c`` the exploration constant; it returns an index into the
node's legal actions. The engine looks one up by name (``MCTSSettings.selection``); the compiled
back end has a twin of each.
"""

from __future__ import annotations

import math

_log, _sqrt, _inf = math.log, math.sqrt, math.inf


def ucb1(n: list, q: list, visits: int, prior, c: float) -> int:
    """UCB1 (Kocsis & Szepesvári 2006): an untried edge first, else argmax ``q + c sqrt(ln N / n)``."""
    if 0 in n:
        return n.index(0)
    k2 = c * c * _log(visits)
    i, best = 0, -_inf
    for j in range(len(n)):
        v = q[j] + _sqrt(k2 / n[j])
        if v > best:
            i, best = j, v
    return i


def ucb1_knowledge(n: list, q: list, visits: int, prior, c: float) -> int:
    """POMCP's UCB with knowledge (mcts.cpp ``GreedyUCB``): an untried legal edge first (its bonus is infinite), else
    argmax ``q + c sqrt(ln(N + 1) / n)``; an edge with q = -inf (illegal: hybridsa/models/knowledge.py) never.

    ``ln(N + 1)``: preferred edges start with a prior count, so every edge of a node may have n > 0 while N = 0.
    The compiled kernel computes the same sums in the same order.
    """
    k2 = c * c * _log(visits + 1)
    i, best = -1, -_inf
    for j in range(len(n)):
        if q[j] == -_inf:
            continue
        if n[j] == 0:
            return j
        v = q[j] + _sqrt(k2 / n[j])
        if v > best:
            i, best = j, v
    return max(i, 0)


def puct(n: list, q: list, visits: int, prior: list, c: float) -> int:
    """PUCT (AlphaZero's): argmax ``q + c P sqrt(N + 1) / (1 + n)``; unvisited edges have q = 0."""
    sq = c * _sqrt(visits + 1)
    i, best = 0, -_inf
    for j in range(len(n)):
        v = q[j] + sq * prior[j] / (1 + n[j])
        if v > best:
            i, best = j, v
    return i


SELECTIONS = {"ucb1": ucb1, "puct": puct}
