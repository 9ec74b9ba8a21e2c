"""RockSample's legal and preferred actions against the published POMCP source's behaviour (rocksample.cpp's
GenerateLegal / GeneratePreferred) on hand-built states; the counters of a history; the compiled rule's agreement
with the Python rule; the 15x15 layout."""

from __future__ import annotations

import numpy as np
import pytest
from numba import njit

from hybridsa.domains.knowledge import published_knowledge
from hybridsa.domains.rocksample import (
    BAD,
    EAST,
    GOOD,
    NONE,
    NORTH,
    SAMPLE,
    SOUTH,
    WEST,
    RockSample,
    make_rocksample,
    rock_positions,
)
from hybridsa.domains.rocksample_knowledge import RockSampleKnowledge
from hybridsa.models.knowledge import action_levels, discount_horizon

# a 5x5 grid with three rocks: (4, 4) north-east, (0, 0) south-west, (2, 4) due north of the centre
ROCKS = [(4, 4), (0, 0), (2, 4)]


def cell(n, x, y):
    return y * n + x


def counters(k, net=(), measured=(), collected=(), certain=()):
    """Counters with the given per-rock entries (dicts rock -> value), the rest 0."""
    c = [0] * (4 * k)
    for block, entries in enumerate((net, measured, collected, certain)):
        for i, v in dict(entries).items():
            c[block * k + i] = v
    return c


@pytest.fixture
def know():
    return RockSampleKnowledge(RockSample(5, ROCKS))


def check(i):
    return 5 + i


def test_on_a_rock_with_more_good_readings_sample_only(know):
    s = cell(5, 4, 4)  # on rock 0
    assert know.preferred(s, counters(3, net={0: 1}, measured={0: 1})) == (SAMPLE,)
    # net 0 (no evidence): never sample; the rock is still interesting and checkable
    pref = know.preferred(s, counters(3, net={0: 0}, measured={0: 2}))
    assert SAMPLE not in pref and check(0) in pref
    assert SAMPLE in know.legal(s, counters(3))


def test_collected_rock_neither_sampled_nor_checked(know):
    s = cell(5, 4, 4)
    c = counters(3, net={0: 3}, collected={0: 1})
    assert SAMPLE not in know.legal(s, c) and check(0) not in know.legal(s, c)
    assert SAMPLE not in know.preferred(s, c) and check(0) not in know.preferred(s, c)


def test_all_remaining_rocks_bad_east_only(know):
    s = cell(5, 2, 2)
    assert know.preferred(s, counters(3, net={0: -1, 1: -2, 2: -1})) == (EAST,)
    # collected rocks do not count: two collected, the third bad
    assert know.preferred(s, counters(3, net={2: -1}, collected={0: 1, 1: 1})) == (EAST,)
    assert know.preferred(s, counters(3, collected={0: 1, 1: 1, 2: 1})) == (EAST,)


def test_moves_toward_interesting_rocks_only(know):
    s = cell(5, 2, 2)
    # rock 1 (south-west) looks bad: only north (rocks 0, 2) and east (rock 0) lead to interesting rocks
    pref = know.preferred(s, counters(3, net={1: -1}, measured={1: 1}))
    assert [a for a in pref if a < SAMPLE] == [NORTH, EAST]
    # every rock interesting: all four moves
    assert [a for a in know.preferred(s, counters(3)) if a < SAMPLE] == [NORTH, EAST, SOUTH, WEST]
    # only rock 2, due north: north alone (no east/west component)
    pref = know.preferred(s, counters(3, net={0: -1, 1: -1}))
    assert [a for a in pref if a < SAMPLE] == [NORTH]
    # on the west edge a rock to the west is impossible; from (0, 4) rock 1 lies south, rocks 0 and 2 east
    assert [a for a in know.preferred(cell(5, 0, 4), counters(3)) if a < SAMPLE] == [EAST, SOUTH]


def test_checks_limited_by_measurements_and_net_count(know):
    s = cell(5, 2, 2)
    c = counters(3, net={0: 1, 1: -1, 2: 0}, measured={0: 1, 1: 1, 2: 4})
    assert {check(0), check(1), check(2)} <= set(know.preferred(s, c))  # |net| < 2, measured < 5
    c = counters(3, net={0: 2, 1: -1, 2: 0}, measured={0: 2, 1: 5, 2: 4})
    pref = know.preferred(s, c)
    assert check(0) not in pref  # |net| = 2: settled
    assert check(1) not in pref  # measured 5 times
    assert check(2) in pref
    c = counters(3, net={2: 1}, measured={2: 1}, certain={2: 1})
    assert check(2) not in know.preferred(s, c)  # read from its own cell: certain (ProbValuable 0 or 1)
    assert check(2) in know.legal(s, c)


def test_legal_moves_stay_on_the_grid(know):
    assert know.legal(cell(5, 0, 0), counters(3)) == (NORTH, EAST, SAMPLE, 5, 6, 7)  # (0, 0) holds rock 1
    assert know.legal(cell(5, 1, 0), counters(3)) == (NORTH, EAST, WEST, 5, 6, 7)
    assert know.legal(cell(5, 4, 2), counters(3)) == (NORTH, EAST, SOUTH, WEST, 5, 6, 7)
    assert know.legal(cell(5, 2, 4), counters(3)) == (EAST, SOUTH, WEST, SAMPLE, 5, 6, 7)


def test_sets_are_subsets_of_the_models():
    know = published_knowledge(make_rocksample(7, 8)[0])
    rng = np.random.default_rng(0)
    for _ in range(500):
        s, c = random_case(know, rng)
        legal = set(know.legal(s, c))
        assert set(know.preferred(s, c)) <= legal <= set(know.model.actions(s))


def test_counters_after_a_history_by_hand():
    m = RockSample(5, ROCKS)
    know = RockSampleKnowledge(m)
    s = cell(5, 2, 2)
    on2 = cell(5, 2, 4)
    history = [
        (check(0), s * 3 + GOOD),
        (check(0), s * 3 + BAD),
        (check(0), s * 3 + GOOD),
        (NORTH, cell(5, 2, 3) * 3 + NONE),
        (NORTH, on2 * 3 + NONE),
        (check(2), on2 * 3 + GOOD),  # from its own cell: exact
        (SAMPLE, on2 * 3 + NONE),
        (check(1), on2 * 3 + BAD),
    ]
    c = know.counters_after(history)
    assert c == counters(3, net={0: 1, 1: -1, 2: 1}, measured={0: 3, 1: 1, 2: 1}, collected={2: 1}, certain={2: 1})
    # sampling off a rock changes nothing
    assert know.counters_after([(SAMPLE, s * 3 + NONE)]) == know.initial()


def random_case(know, rng):
    """A random cell and counters (nets in [-3, 3], measured in [0, 6], flags at random)."""
    k = know.k
    s = int(rng.integers(know.n * know.n))
    c = (
        list(rng.integers(-3, 4, k))
        + list(rng.integers(0, 7, k))
        + list((rng.random(k) < 0.3).astype(int))
        + list((rng.random(k) < 0.2).astype(int))
    )
    return s, [int(v) for v in c]


@njit
def compiled_levels(rule, s, c, data, out):
    return action_levels(rule, s, c, data, out)


@pytest.mark.parametrize("nk", [(7, 8), (5, 3)])
def test_compiled_rule_equals_python_rule(nk):
    m = make_rocksample(*nk)[0]
    know = published_knowledge(m)
    rule, data = know.rule()
    rng = np.random.default_rng(1)
    out = np.zeros(m.num_actions, dtype=np.int64)
    for _ in range(3000):
        s, c = random_case(know, rng)
        npref = compiled_levels(rule, s, np.array(c, dtype=np.int64), data, out)
        want = know.levels(s, c)
        assert out.tolist() == want, (s, c)
        assert npref == want.count(2)


def test_levels_at_the_exit_and_knowledge_settings():
    m, _ = make_rocksample(7, 8)
    know = RockSampleKnowledge(m, tree="legal", rollout="pure", prior_value=1.0)
    assert (know.tree, know.rollout, know.prior_count, know.prior_value) == (1, 0, 10, 1.0)
    assert RockSampleKnowledge(m).prior_value == 10.0 and know.reward_range == 20.0
    assert know.preferred(m.exit, know.initial()) == ()
    with pytest.raises(ValueError, match="tree knowledge"):
        RockSampleKnowledge(m, tree="smart")
    with pytest.raises(ValueError, match="no published knowledge"):
        published_knowledge(object())


def test_discount_horizon():
    assert discount_horizon(0.95) == 90  # 0.95**89 = 0.0104, 0.95**90 = 0.0099
    assert 0.95**90 < 0.01 < 0.95**89


def test_15_15_layout():
    rocks, start = rock_positions(15, 15)
    assert len(set(rocks)) == 15 and all(0 <= x < 15 and 0 <= y < 15 for x, y in rocks) and start == (0, 9)
    m, s0 = make_rocksample(15, 15)
    assert s0 == cell(15, 0, 9) and m.num_hidden == 2**15
    assert m.lower().bit_rows  # 148M rows per (s, x, a): bit rows instead (tests/planners/test_bit_rows.py)
    with pytest.raises(ValueError, match="lower_bit_rows"):
        m.lower_dense()
