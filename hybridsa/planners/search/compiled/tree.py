"""The compiled search tree: a struct of arrays with a fixed capacity that doubles on demand.

A node is a history ``(a, o)*`` from the root (always node 0).  Its edges are the node state's
legal actions, in the model's order: slot ``j`` of node ``n`` is action
``legal[node_state[n], j]`` (the Python engine keeps the same order, so ties break alike).

Shapes (N = capacity, A = number of actions, Z = number of observation ids):

=============  ==========  =======  ========================================================
array          shape       dtype    meaning
=============  ==========  =======  ========================================================
node_visits    (N,)        int64    simulations through the node
node_state     (N,)        int64    observable state at expansion (fixes the legal slots)
node_obs       (N,)        int64    observation id on the edge into the node (-1 at root)
node_next      (N,)        int32    next sibling under the same (parent, slot), -1 at the end
edge_n         (N, A)      int64    visits of (node, slot)
edge_q         (N, A)      float64  running mean return of (node, slot)
child_head     (N, A)      int32    first child of (node, slot), -1 if none
child_dense    (N, A, Z)   int32    child of (node, slot, o), -1 if none; (1, 1, 1) when sparse
count          (1,)        int64    nodes in use (an array so the kernel can advance it)
=============  ==========  =======  ========================================================

Children of an edge are found through ``child_dense`` when ``A * Z <= DENSE_MAX`` (Tiger: one
load) and otherwise by walking the edge's sibling list: the lowered rows of every domain here
have at most 4 outcomes, so a list is at most 4 long, needs no hashing and grows with the nodes.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

#: Dense child tables up to this many (slot, observation) pairs per node (int32: 256 B per node).
DENSE_MAX = 64

_FIELDS = ("node_visits", "node_state", "node_obs", "node_next", "edge_n", "edge_q", "child_head", "child_dense")
#: each field's value in a fresh node, and its dtype
_INITIAL = {
    "node_visits": (0, np.int64),
    "node_state": (0, np.int64),
    "node_obs": (-1, np.int64),
    "node_next": (-1, np.int32),
    "edge_n": (0, np.int64),
    "edge_q": (0.0, np.float64),
    "child_head": (-1, np.int32),
    "child_dense": (-1, np.int32),
}


class TreeArrays(NamedTuple):
    """The tree as the kernel reads it, by name (the module docstring gives the shapes); ``dense`` says whether
    children are found through ``child_dense``.  ``node_belief (N, X)`` and ``edge_prior (N, A)`` are guided
    search's (each node's categorical belief and its edges' PUCT prior, hybridsa/planners/search/compiled/guided.py);
    (1, 1) placeholders in a plain tree."""

    node_visits: np.ndarray
    node_state: np.ndarray
    node_obs: np.ndarray
    node_next: np.ndarray
    edge_n: np.ndarray
    edge_q: np.ndarray
    child_head: np.ndarray
    child_dense: np.ndarray
    dense: bool
    count: np.ndarray
    node_belief: np.ndarray
    edge_prior: np.ndarray


#: the node_belief / edge_prior of a tree without them (never read: the kernel reads them for guided search only)
NO_NODE_TABLE = np.zeros((1, 1))


class CompiledTree:
    """Owns the tree arrays; the kernel works on :meth:`arrays`.

    Args:
        num_actions: A (slots per node).
        num_observations: Z (observation ids).
        capacity: initial number of nodes (doubles when the search needs more).
    """

    def __init__(self, num_actions: int, num_observations: int, capacity: int = 4096):
        if capacity < 1:
            raise ValueError(f"tree capacity must be >= 1, got {capacity}")
        self.num_actions, self.num_observations = int(num_actions), int(num_observations)
        self.dense = self.num_actions * self.num_observations <= DENSE_MAX
        self._alloc(int(capacity))

    def _alloc(self, n: int) -> None:
        A, Z = self.num_actions, self.num_observations
        shapes = {
            "node_visits": (n,),
            "node_state": (n,),
            "node_obs": (n,),
            "node_next": (n,),
            "edge_n": (n, A),
            "edge_q": (n, A),
            "child_head": (n, A),
            "child_dense": (n, A, Z) if self.dense else (1, 1, 1),
        }
        for f in _FIELDS:
            fill, dtype = _INITIAL[f]
            setattr(self, f, np.full(shapes[f], fill, dtype=dtype))
        self.count = np.zeros(1, dtype=np.int64)
        self._views = None  # (TreeArrays, the same as a plain tuple), built on first use after each allocation

    @property
    def capacity(self) -> int:
        return len(self.node_visits)

    @property
    def num_nodes(self) -> int:
        return int(self.count[0])

    def clear(self) -> None:
        """Drop every node (keeps the capacity).

        Only the nodes in use are reset to their initial values: the kernel writes a node only once it
        has counted it, so every node at or past the count is still as allocated.  Why: reallocating
        the whole capacity took ~35 µs, a fifth of a 3-simulation decision.
        """
        self._reset_nodes(0, self.num_nodes)
        self.count[0] = 0

    def _reset_nodes(self, lo: int, hi: int) -> None:
        """Give nodes ``lo .. hi - 1`` the values :meth:`_alloc` gives (a subclass with more arrays extends it)."""
        for f in _FIELDS:
            if f != "child_dense" or self.dense:
                getattr(self, f)[lo:hi] = _INITIAL[f][0]

    def new_root(self, s: int) -> None:
        """Clear the tree and add the root (node 0) in observable state ``s``."""
        self.clear()
        self.node_state[0] = s
        self.count[0] = 1

    def grow(self) -> None:
        """Double the capacity, keeping every node (nothing is ever truncated)."""
        old = {f: getattr(self, f) for f in _FIELDS}
        n, count = self.capacity, self.num_nodes
        self._alloc(2 * n)
        for f, arr in old.items():
            if f == "child_dense" and not self.dense:
                continue
            getattr(self, f)[:n] = arr
        self.count[0] = count

    def arrays(self) -> TreeArrays:
        """The tree's arrays by name (:class:`TreeArrays`), as the kernel reads them (the same object until the
        arrays are reallocated)."""
        return self._cached_views()[0]

    def plain_arrays(self) -> tuple:
        """:meth:`arrays` as a plain tuple (numba dispatches on a plain tuple faster: planner.py, ``_batch``)."""
        return self._cached_views()[1]

    def _cached_views(self) -> tuple:
        if self._views is None:
            named = TreeArrays(
                self.node_visits,
                self.node_state,
                self.node_obs,
                self.node_next,
                self.edge_n,
                self.edge_q,
                self.child_head,
                self.child_dense,
                self.dense,
                self.count,
                *self._node_tables(),
            )
            self._views = (named, tuple(named))
        return self._views

    def _node_tables(self) -> tuple[np.ndarray, np.ndarray]:
        """``(node_belief, edge_prior)``: placeholders here; GuidedTree's real ones."""
        return NO_NODE_TABLE, NO_NODE_TABLE

    def child(self, node: int, slot: int, o: int) -> int:
        """The child of ``(node, slot)`` reached by observation ``o``, or -1."""
        return int(_find_child(self.arrays(), node, slot, o))

    def reroot(self, new_root: int) -> None:
        """Keep only the subtree of ``new_root``, renumbered breadth-first from 0, in place (same capacity).

        Why in place: reallocating the capacity and copying it cost ~3 ms a decision on a grown tree (the SeaGrid
        strait at 0.05 s); this moves the kept nodes down and resets the ones it frees, O(nodes in use).
        """
        used = self.num_nodes
        order = subtree_order(self.child_head, self.node_next, int(new_root), used)
        k = len(order)
        remap = np.full(used + 1, -1, dtype=np.int32)  # index -1 (no child) reads the last entry: stays -1
        remap[order] = np.arange(k, dtype=np.int32)
        for f in ("node_visits", "node_state", "node_obs", "edge_n", "edge_q"):
            arr = getattr(self, f)
            arr[:k] = arr[order]  # the fancy index copies first, so the overlap is safe
        self.node_next[:k] = remap[self.node_next[order]]
        self.child_head[:k] = remap[self.child_head[order]]
        if self.dense:
            self.child_dense[:k] = remap[self.child_dense[order]]
        self._reset_nodes(k, used)
        self.node_next[0], self.node_obs[0] = -1, -1
        self.count[0] = k


@njit(cache=True)
def find_child(node_obs, node_next, child_head, child_dense, dense, node, slot, o):
    """Child of ``(node, slot)`` by observation ``o``, or -1 (the kernel inlines the same lookup)."""
    if dense:
        return child_dense[node, slot, o]
    c = child_head[node, slot]
    while c >= 0 and node_obs[c] != o:
        c = node_next[c]
    return c


@njit(cache=True)
def _find_child(t, node, slot, o):
    return find_child(t.node_obs, t.node_next, t.child_head, t.child_dense, t.dense, node, slot, o)


@njit(cache=True)
def subtree_order(child_head, node_next, root, num_nodes):
    """Node ids of ``root``'s subtree in breadth-first order, shape (k,) int64."""
    order = np.empty(num_nodes, dtype=np.int64)
    order[0] = root
    k, i = 1, 0
    A = child_head.shape[1]
    while i < k:
        n = order[i]
        i += 1
        for j in range(A):
            c = child_head[n, j]
            while c >= 0:
                order[k] = c
                k += 1
                c = node_next[c]
    return order[:k]


@njit(cache=True)
def root_summary(edge_n, edge_q, legal, k, num_actions, by_visits):
    """The root's ``(action, value, q (A,), visits (A,))`` from its edges ``edge_n``, ``edge_q`` (slot order) and
    its first ``k`` legal actions ``legal``: ``q`` NaN and ``visits`` 0 where an action is illegal or unvisited;
    ``value`` the largest visited Q (NaN if none); ``action`` the most visited (``by_visits``) or the one with the
    largest visited Q, the lowest action id among ties (``np.argmax`` / ``np.nanargmax``), ``legal[0]`` if none."""
    q = np.full(num_actions, np.nan)
    visits = np.zeros(num_actions, dtype=np.int64)
    for j in range(k):
        a = legal[j]
        visits[a] = edge_n[j]
        if edge_n[j] > 0:
            q[a] = edge_q[j]
    action, value, most = legal[0], np.nan, 0
    for a in range(num_actions):
        if visits[a] > 0 and (math.isnan(value) or q[a] > value):
            value = q[a]
            if not by_visits:
                action = a
        if by_visits and visits[a] > most:
            most, action = visits[a], a
    return action, value, q, visits
