"""Tag's legal and preferred actions, as in Silver & Veness's POMCP source (tag.cpp, ``TAG::GeneratePreferred``;
its ``GenerateLegal`` is the simulator's default: every action; paraphrased, no code copied).

Counters of a history (:class:`~hybridsa.models.knowledge.ActionKnowledge`): ``started`` (the history is not
empty), ``last`` (the last action) and ``seen`` (the last observation showed the opponent in the robot's cell).

* **Legal:** all five actions (as the model's).
* **Preferred:**

  1. an empty history: none (tag.cpp: "we don't know where we are yet"; the engines fall back to the legal set);
  2. the last observation showed the opponent and the robot is in a corner cell (the corridor's four ends, the
     room's two top corners: tag.cpp's ``IsCorner``): ``tag`` only;
  3. otherwise the moves that do not double back (the opposite of the last action) and do not run into a wall.

In tag.cpp only a move observes the opponent (``GetObservation`` shows it for actions < 4); this Tag's observation
shows it after a tag too (Pineau et al.'s), so ``seen`` counts moves only, as the source's history would.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import types
from numba.extending import overload

from hybridsa.domains.tag import MAP, TAG, Tag
from hybridsa.models.knowledge import LEGAL, PREFERRED, ActionKnowledge, action_levels

#: tag.cpp's ``IsCorner`` cells, (column, row) with row 0 at the bottom
CORNERS = ((0, 0), (0, 1), (9, 0), (9, 1), (5, 4), (7, 4))
STARTED, LAST, SEEN = 0, 1, 2


class TagRule(NamedTuple):
    """The compiled rule's type (scalars only: numba picks :func:`action_levels`' implementation by it)."""

    cells: int


def opposite(d: int) -> int:
    """The move opposite to move ``d`` (N<->S, E<->W)."""
    return (d + 2) % 4


class TagKnowledge(ActionKnowledge):
    """POMCP's knowledge for :class:`~hybridsa.domains.tag.Tag` (the module docstring).

    Args:
        model: the Tag (on its standard map: the corners are tag.cpp's).
        tree, rollout, prior_count, prior_value: see :class:`~hybridsa.models.knowledge.ActionKnowledge`.
    """

    #: the largest one-step reward (a successful tag)
    top_value = 10.0
    #: tag.cpp's ``RewardRange`` (10 per opponent; this Tag's rewards span [-10, 10])
    reward_range = 10.0
    counter_names = ("started", "last", "seen")

    def __init__(self, model: Tag, tree="preferred", rollout="preferred", prior_count=10, prior_value=None):
        if not isinstance(model, Tag):
            raise TypeError(f"TagKnowledge needs a Tag, got {type(model).__name__}")
        if model.cells != Tag(grid=MAP).cells:
            raise ValueError("TagKnowledge knows the corners of the standard map only (tag.cpp's)")
        self.model = model
        self.num_actions, self.num_observations = model.num_actions, 2 * model.num_states
        self.corner = [model.cells[i] in CORNERS for i in range(model.num_states)]
        super().__init__(tree, rollout, prior_count, prior_value)

    def initial(self) -> list[int]:
        return [0, 0, 0]

    def updates(self, a: int, o: int) -> list[tuple[int, int, int]]:
        return [(STARTED, 0, 1), (LAST, 0, a), (SEEN, 0, (o % 2) if a != TAG else 0)]

    def legal(self, s: int, c) -> tuple[int, ...]:
        return self.model.actions(s)

    def preferred(self, s: int, c) -> tuple[int, ...]:
        if not c[STARTED]:
            return ()
        if c[SEEN] and self.corner[s]:
            return (TAG,)
        nb = self.model.neighbour[s]
        return tuple(d for d in range(4) if c[LAST] != opposite(d) and nb[d] != s)

    def rule(self) -> tuple[TagRule, np.ndarray]:
        """``(TagRule(cells), table (cells, 5) int64)``: each cell's four neighbours (itself at a wall) and whether
        it is a corner."""
        table = np.array([[*self.model.neighbour[s], int(self.corner[s])] for s in range(self.model.num_states)])
        return TagRule(self.model.num_states), table.astype(np.int64)


@overload(action_levels)
def _tag_levels(rule, s, counters, data, out):
    """The compiled twin of :meth:`TagKnowledge.legal` and :meth:`~TagKnowledge.preferred`."""
    if not (isinstance(rule, types.BaseNamedTuple) and rule.instance_class is TagRule):
        return None

    def impl(rule, s, counters, data, out):
        for a in range(out.shape[0]):
            out[a] = LEGAL
        if counters[STARTED] == 0:
            return 0
        if counters[SEEN] != 0 and data[s, 4] != 0:
            out[TAG] = PREFERRED
            return 1
        m = 0
        for d in range(4):
            if counters[LAST] != (d + 2) % 4 and data[s, d] != s:  # no doubling back, no wall
                out[d] = PREFERRED
                m += 1
        return m

    return impl
