"""RockSample's legal and preferred actions, as in Silver & Veness's POMCP source (rocksample.cpp,
``ROCKSAMPLE::GenerateLegal`` and ``ROCKSAMPLE::GeneratePreferred``; paraphrased, no code copied).

Counters of a history (``K = 4k`` for k rocks; :class:`~hybridsa.models.knowledge.ActionKnowledge`):

=============  ======  ===============================================================================
counter        index   meaning (the POMCP state's per-rock entry)
=============  ======  ===============================================================================
net            i       good minus bad readings of rock i (``Count``)
measured       k + i   readings of rock i (``Measured``)
collected      2k + i  rock i has been sampled (``Collected``)
certain        3k + i  a reading of rock i from its own cell (exact: POMCP's ``ProbValuable`` is 0 or 1)
=============  ======  ===============================================================================

* **Legal** (``GenerateLegal``): the moves that stay on the grid (east always: it exits from the east column),
  ``sample`` on a rock's cell only while that rock is not collected, ``check i`` only while rock i is not collected.
  The model's own legal set (hybridsa/domains/rocksample.py) also allows sampling and checking a collected rock.
* **Preferred** (``GeneratePreferred``), in order:

  1. on the cell of an uncollected rock with net > 0: ``sample`` only;
  2. if every uncollected rock has net < 0 ("all bad", also when none is left): ``east`` only (to the exit);
  3. otherwise the moves toward a rock that is still interesting (uncollected, net >= 0): north, south, west when
     such a rock lies that way and the move stays on the grid, east when such a rock lies east; and ``check i``
     for each rock i that is uncollected, not certain, measured fewer than 5 times and has |net| < 2.
     The set may be empty (the engines then fall back to the legal set in rollouts).

POMCP's ``ProbValuable`` is exactly 0 or 1 only after an exact reading (distance 0, efficiency 1): the
``certain`` counter.  (Its floating product could also round to 1 after some 35 readings in one direction; the
``measured < 5`` test stops the rule from asking for those.)
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import types
from numba.extending import overload

from hybridsa.domains.rocksample import EAST, GOOD, NONE, NORTH, SAMPLE, SOUTH, WEST, RockSample
from hybridsa.models.knowledge import LEGAL, PREFERRED, ActionKnowledge, action_levels

#: readings of a rock after which checking it is no longer preferred, and the |net| at which it is settled
MAX_MEASURED, SETTLED = 5, 2


class RockSampleRule(NamedTuple):
    """The compiled rule's type (scalars only: numba picks :func:`action_levels`' implementation by it)."""

    n: int
    k: int


class RockSampleKnowledge(ActionKnowledge):
    """POMCP's knowledge for a :class:`~hybridsa.domains.rocksample.RockSample` (the module docstring).

    Args:
        model: the RockSample.
        tree, rollout, prior_count, prior_value: see :class:`~hybridsa.models.knowledge.ActionKnowledge`.
    """

    #: the largest one-step reward (sampling a good rock, exiting)
    top_value = 10.0
    #: rocksample.cpp's ``RewardRange``
    reward_range = 20.0

    def __init__(self, model: RockSample, tree="preferred", rollout="preferred", prior_count=10, prior_value=None):
        if not isinstance(model, RockSample):
            raise TypeError(f"RockSampleKnowledge needs a RockSample, got {type(model).__name__}")
        self.model = model
        self.n, self.k = model.n, model.k
        self.num_actions, self.num_observations = model.num_actions, model.num_observations
        self.counter_names = tuple(
            f"{name}{i}" for name in ("net", "measured", "collected", "certain") for i in range(self.k)
        )
        super().__init__(tree, rollout, prior_count, prior_value)

    def initial(self) -> list[int]:
        return [0] * (4 * self.k)

    def updates(self, a: int, o: int) -> list[tuple[int, int, int]]:
        k, cell, signal = self.k, o // 3, o % 3
        if cell >= self.n * self.n:  # the exit: nothing more happens
            return []
        if a == SAMPLE:
            i = self.model.rock_at.get(cell)
            return [] if i is None else [(2 * k + i, 0, 1)]
        if a > SAMPLE and signal != NONE:
            i = a - 5
            out = [(i, 1, 1 if signal == GOOD else -1), (k + i, 1, 1)]
            if self.model.accuracy[cell][i] >= 1.0:  # read from the rock's own cell: exact
                out.append((3 * k + i, 0, 1))
            return out
        return []

    def legal(self, s: int, c) -> tuple[int, ...]:
        n, k = self.n, self.k
        if s >= n * n:
            return self.model.actions(s)
        x, y = s % n, s // n
        acts = [EAST]
        if y + 1 < n:
            acts.append(NORTH)
        if y > 0:
            acts.append(SOUTH)
        if x > 0:
            acts.append(WEST)
        i = self.model.rock_at.get(s)
        if i is not None and not c[2 * k + i]:
            acts.append(SAMPLE)
        acts.extend(5 + j for j in range(k) if not c[2 * k + j])
        return tuple(sorted(acts))

    def preferred(self, s: int, c) -> tuple[int, ...]:
        n, k = self.n, self.k
        if s >= n * n:
            return ()
        x, y = s % n, s // n
        i = self.model.rock_at.get(s)
        if i is not None and not c[2 * k + i] and c[i] > 0:
            return (SAMPLE,)
        north = south = east = west = False
        all_bad = True
        for j, (rx, ry) in enumerate(self.model.rocks):
            if not c[2 * k + j] and c[j] >= 0:
                all_bad = False
                north |= ry > y
                south |= ry < y
                west |= rx < x
                east |= rx > x
        if all_bad:
            return (EAST,)
        acts = []
        if north and y + 1 < n:
            acts.append(NORTH)
        if east:
            acts.append(EAST)
        if south and y > 0:
            acts.append(SOUTH)
        if west and x > 0:
            acts.append(WEST)
        for j in range(k):
            if not c[2 * k + j] and not c[3 * k + j] and c[k + j] < MAX_MEASURED and abs(c[j]) < SETTLED:
                acts.append(5 + j)
        return tuple(sorted(acts))

    def rule(self) -> tuple[RockSampleRule, np.ndarray]:
        """``(RockSampleRule(n, k), rocks (k, 2) int64 of (x, y))``."""
        return RockSampleRule(self.n, self.k), np.array(self.model.rocks, dtype=np.int64).reshape(self.k, 2)


@overload(action_levels)
def _rocksample_levels(rule, s, counters, data, out):
    """The compiled twin of :meth:`RockSampleKnowledge.legal` and :meth:`~RockSampleKnowledge.preferred`."""
    if not (isinstance(rule, types.BaseNamedTuple) and rule.instance_class is RockSampleRule):
        return None

    def impl(rule, s, counters, data, out):
        n, k = rule.n, rule.k
        for a in range(out.shape[0]):
            out[a] = 0
        if s >= n * n:  # the exit (never acted in): the model's one action
            out[NORTH] = LEGAL
            return 0
        x, y = s % n, s // n
        # legal: moves on the grid, sample on an uncollected rock, checks of uncollected rocks
        out[EAST] = LEGAL
        if y + 1 < n:
            out[NORTH] = LEGAL
        if y > 0:
            out[SOUTH] = LEGAL
        if x > 0:
            out[WEST] = LEGAL
        here = -1
        for j in range(k):
            if data[j, 0] == x and data[j, 1] == y:
                here = j
            if counters[2 * k + j] == 0:
                out[5 + j] = LEGAL
        if here >= 0 and counters[2 * k + here] == 0:
            out[SAMPLE] = LEGAL
            if counters[here] > 0:  # rule 1: sample a rock with more good readings than bad
                out[SAMPLE] = PREFERRED
                return 1
        north = south = east = west = False
        all_bad = True
        for j in range(k):
            if counters[2 * k + j] == 0 and counters[j] >= 0:
                all_bad = False
                north |= data[j, 1] > y
                south |= data[j, 1] < y
                west |= data[j, 0] < x
                east |= data[j, 0] > x
        if all_bad:  # rule 2: every remaining rock looks bad: head for the exit
            out[EAST] = PREFERRED
            return 1
        m = 0  # rule 3: moves toward interesting rocks, checks of unsettled rocks
        if north and y + 1 < n:
            out[NORTH] = PREFERRED
            m += 1
        if east:
            out[EAST] = PREFERRED
            m += 1
        if south and y > 0:
            out[SOUTH] = PREFERRED
            m += 1
        if west and x > 0:
            out[WEST] = PREFERRED
            m += 1
        for j in range(k):
            net = counters[j]
            if (
                counters[2 * k + j] == 0
                and counters[3 * k + j] == 0
                and counters[k + j] < MAX_MEASURED
                and -SETTLED < net < SETTLED
            ):
                out[5 + j] = PREFERRED
                m += 1
        return m

    return impl
