"""The search tree of the MCTS engine, as a struct of arrays indexed by node id.

Python lists rather than numpy arrays: list indexing is the cheapest access plain Python has
(numpy scalar indexing is ~10x slower), and re-rooting is a copy of a few lists. The compiled
back end (``hybridsa.planners.search.compiled``) keeps the same fields as numpy arrays.

Fields, for ``N`` nodes; node ``i`` has ``k_i = len(actions[i])`` legal actions:

=============  ===========================  ===========================================================
field          shape                        meaning
=============  ===========================  ===========================================================
``visits``     (N,) int                     simulations that passed through the node
``actions``    (N,) tuple of k_i ints       the legal actions, in the model's order
``child_n``    (N,) list of k_i ints        visits of each action edge
``child_q``    (N,) list of k_i floats      running mean return of each action edge
``children``   (N,) list of k_i dicts|None  ``observation -> child id`` per action edge (None: none yet)
``prior``      (N,) list of k_i floats|None PUCT prior per action (None without a prior)
``state``      (N,) observable states       the node's observable state ``s``
``origin``     (N,) tuples                  ``(parent, a, s, o)``: how the node was reached (root: parent None)
``belief``     (N,) Belief|None             the node's belief, filled lazily (root: given)
=============  ===========================  ===========================================================
"""

from __future__ import annotations

from collections.abc import Hashable


class Tree:
    """A search tree; ``root`` is a node id or None (empty)."""

    __slots__ = ("actions", "belief", "child_n", "child_q", "children", "origin", "prior", "root", "state", "visits")

    def __init__(self):
        self.clear()

    def clear(self) -> None:
        """Drop every node."""
        self.visits: list[int] = []
        self.actions: list[tuple] = []
        self.child_n: list[list[int]] = []
        self.child_q: list[list[float]] = []
        self.children: list[list] = []
        self.prior: list = []
        self.state: list = []
        self.origin: list = []
        self.belief: list = []
        self.root: int | None = None

    def __len__(self) -> int:
        return len(self.visits)

    def add(self, s: Hashable, actions: tuple, origin: tuple, belief=None, prior=None) -> int:
        """Append a node with unvisited edges; returns its id."""
        k = len(actions)
        self.visits.append(0)
        self.actions.append(actions)
        self.child_n.append([0] * k)
        self.child_q.append([0.0] * k)
        self.children.append([None] * k)
        self.prior.append(prior)
        self.state.append(s)
        self.origin.append(origin)
        self.belief.append(belief)
        return len(self.visits) - 1

    def child(self, node: int, a, o: Hashable) -> int | None:
        """The child reached by action ``a`` (a model action, not an index) and observation ``o``."""
        try:
            i = self.actions[node].index(a)
        except ValueError:
            return None
        kd = self.children[node][i]
        return kd.get(o) if kd else None

    def keep_subtree(self, new_root: int) -> None:
        """Keep only the subtree of ``new_root``, renumbered from 0 (so memory does not grow).

        Beliefs are dropped (they are derived again lazily from the new root's).
        """
        order, index = [new_root], {new_root: 0}
        for node in order:
            for kd in self.children[node]:
                if kd:
                    for c in kd.values():
                        index[c] = len(order)
                        order.append(c)
        remap = lambda kd: None if kd is None else {o: index[c] for o, c in kd.items()}
        self.visits = [self.visits[i] for i in order]
        self.actions = [self.actions[i] for i in order]
        self.child_n = [self.child_n[i] for i in order]
        self.child_q = [self.child_q[i] for i in order]
        self.children = [[remap(kd) for kd in self.children[i]] for i in order]
        self.prior = [self.prior[i] for i in order]
        self.state = [self.state[i] for i in order]
        self.origin = [
            (index.get(p), a, s2, o) if p is not None else (None, a, s2, o)
            for p, a, s2, o in (self.origin[i] for i in order)
        ]
        self.origin[0] = (None, None, self.state[0], None)
        self.belief = [None] * len(order)
        self.root = 0
