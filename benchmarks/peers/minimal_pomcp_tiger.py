"""A minimal hand-written numba POMCP for Tiger: the peer of benchmarks/peers/peer_minimal_numba.py.

It is what one would write in an afternoon, not our engine: one problem hard-coded, no plug-ins, no tree reuse.
Continuing ("reset") Tiger: hidden state 0 tiger-left / 1 tiger-right; actions 0 listen (-1), 1 open-left and
2 open-right (+10 for the treasure, -100 for the tiger); listening hears the tiger's side with probability 0.85;
opening a door resets the tiger uniformly and gives an uninformative observation (hear-left/right, 1/2 each).

The search: the state of each simulation sampled at the root from the exact belief, UCB1 in the tree (unvisited
actions first), one node expanded per simulation, uniformly random rollouts to the depth, the tree a dense
``(max_nodes, A, Z)`` child table with visit counts and value sums per (node, action).  ``np.random`` is numba's
own generator (not numpy's), seeded explicitly inside the kernel, so a seed gives the same result in any process.
"""

from __future__ import annotations

import numpy as np
from numba import njit

A, Z = 3, 2  # actions (listen, open-left, open-right), observations (hear-left, hear-right)
LISTEN, OPEN_LEFT, OPEN_RIGHT = 0, 1, 2
ACCURACY = 0.85


@njit(cache=True)
def tiger_step(x: int, a: int) -> tuple[int, int, float]:
    """One step of the world from hidden state ``x``: ``(x2, o, r)``."""
    if a == LISTEN:
        o = x if np.random.random() < ACCURACY else 1 - x
        return x, o, -1.0
    r = -100.0 if x == a - 1 else 10.0  # open-left (1) meets the tiger on the left (0), open-right (2) on the right
    return int(np.random.random() < 0.5), int(np.random.random() < 0.5), r


@njit(cache=True)
def search(belief, n_sims: int, depth: int, gamma: float, c: float, seed: int):
    """``n_sims`` simulations from a fresh root at ``belief`` = (P(tiger-left), P(tiger-right)).

    Returns the root's ``(q, visits)``, each of shape (A,): mean discounted return and visit count per action.
    """
    np.random.seed(seed)
    max_nodes = n_sims + 1  # one expansion per simulation: the tree never fills
    child = np.full((max_nodes, A, Z), -1, dtype=np.int64)  # child[node, a, o]: the node after (a, o), -1 if none
    n = np.zeros((max_nodes, A), dtype=np.int64)  # visits of (node, a)
    w = np.zeros((max_nodes, A))  # sums of the discounted returns from (node, a)
    n_nodes = 1  # node 0 is the root
    path_node = np.empty(depth, dtype=np.int64)
    path_a = np.empty(depth, dtype=np.int64)
    path_r = np.empty(depth)
    for _ in range(n_sims):
        x = 0 if np.random.random() < belief[0] else 1  # root sampling
        node, plen, leaf = 0, 0, 0.0
        for d in range(depth):
            # --- UCB1: an unvisited action first, else argmax q + c sqrt(ln N / n)
            a = -1
            for b in range(A):
                if n[node, b] == 0:
                    a = b
                    break
            if a < 0:
                log_n = np.log(n[node, 0] + n[node, 1] + n[node, 2])
                best = -np.inf
                for b in range(A):
                    v = w[node, b] / n[node, b] + c * np.sqrt(log_n / n[node, b])
                    if v > best:
                        a, best = b, v
            x, o, r = tiger_step(x, a)
            path_node[plen], path_a[plen], path_r[plen] = node, a, r
            plen += 1
            if d + 1 == depth:  # the depth is reached: nothing follows
                break
            nxt = child[node, a, o]
            if nxt >= 0:  # down the tree
                node = nxt
                continue
            child[node, a, o] = n_nodes  # --- expand one node, then a random rollout for the steps left
            n_nodes += 1
            disc = 1.0
            for _ in range(depth - d - 1):
                x, o, r = tiger_step(x, np.random.randint(0, A))
                leaf += disc * r
                disc *= gamma
            break
        g = leaf  # --- backup: g = r + gamma g along the path, from the leaf up
        for k in range(plen - 1, -1, -1):
            g = path_r[k] + gamma * g
            n[path_node[k], path_a[k]] += 1
            w[path_node[k], path_a[k]] += g
    return w[0] / np.maximum(n[0], 1), n[0].copy()
