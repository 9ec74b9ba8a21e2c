"""Tag's legal and preferred actions against the published POMCP source's behaviour (tag.cpp's GeneratePreferred) on
hand-built histories; the counters of a history; the compiled rule's agreement with the Python rule."""

from __future__ import annotations

import numpy as np
import pytest
from numba import njit

from hybridsa.domains.knowledge import published_knowledge
from hybridsa.domains.tag import EAST, NORTH, SOUTH, TAG, WEST, Tag
from hybridsa.domains.tag_knowledge import TagKnowledge
from hybridsa.models.knowledge import action_levels


@pytest.fixture
def know():
    return TagKnowledge(Tag())


def obs(s, seen):
    return 2 * s + int(seen)


def test_empty_history_prefers_nothing(know):
    m = know.model
    s = m.index[(3, 0)]
    assert know.preferred(s, know.initial()) == ()
    assert know.legal(s, know.initial()) == (NORTH, EAST, SOUTH, WEST, TAG)
    assert know.rollout_actions(s, know.initial()) == (NORTH, EAST, SOUTH, WEST, TAG)  # falls back to legal


def test_opponent_seen_in_a_corner_tag_only(know):
    m = know.model
    for corner in ((0, 0), (0, 1), (9, 0), (9, 1), (5, 4), (7, 4)):
        s = m.index[corner]
        assert know.preferred(s, know.counters_after([(WEST, obs(s, True))])) == (TAG,)
    # seen away from a corner: moves only (tag.cpp tags from a corner only)
    s = m.index[(3, 1)]
    assert TAG not in know.preferred(s, know.counters_after([(EAST, obs(s, True))]))


def test_no_doubling_back_and_no_walls(know):
    m = know.model
    s = m.index[(3, 0)]  # bottom row: south is a wall
    assert know.preferred(s, know.counters_after([(EAST, obs(s, False))])) == (NORTH, EAST)  # not west, not south
    assert know.preferred(s, know.counters_after([(NORTH, obs(s, False))])) == (NORTH, EAST, WEST)  # not south
    s = m.index[(0, 0)]  # corner, not seen: north and east; west and south are walls
    assert know.preferred(s, know.counters_after([(WEST, obs(s, False))])) == (NORTH,)  # east doubles back
    s = m.index[(6, 3)]  # the room: every direction open
    assert know.preferred(s, know.counters_after([(SOUTH, obs(s, False))])) == (EAST, SOUTH, WEST)
    # after a tag nothing is "back": every open direction
    assert know.preferred(s, know.counters_after([(TAG, obs(s, False))])) == (NORTH, EAST, SOUTH, WEST)


def test_counters_after_a_history_by_hand(know):
    m = know.model
    s = m.index[(0, 0)]
    assert know.counters_after([(EAST, obs(s, False)), (NORTH, obs(s, True))]) == [1, NORTH, 1]
    # a tag's observation never shows the opponent (tag.cpp's GetObservation: moves only)
    assert know.counters_after([(NORTH, obs(s, True)), (TAG, obs(s, True))]) == [1, TAG, 0]
    assert TAG not in know.preferred(s, [1, TAG, 0])


@njit
def compiled_levels(rule, s, c, data, out):
    return action_levels(rule, s, c, data, out)


def test_compiled_rule_equals_python_rule():
    know = published_knowledge(Tag())
    rule, data = know.rule()
    out = np.zeros(5, dtype=np.int64)
    for s in range(know.model.num_states):
        for c in [[0, 0, 0], *([1, a, seen] for a in range(5) for seen in (0, 1))]:
            n = compiled_levels(rule, s, np.array(c, dtype=np.int64), data, out)
            assert out.tolist() == know.levels(s, c), (s, c)
            assert n == know.levels(s, c).count(2)


def test_reward_range_and_refusals():
    assert TagKnowledge(Tag()).reward_range == 10.0  # tag.cpp: 10 per opponent
    with pytest.raises(TypeError):
        TagKnowledge(object())
    with pytest.raises(ValueError, match="standard map"):
        TagKnowledge(Tag(grid=("oooo", "oooo")))
