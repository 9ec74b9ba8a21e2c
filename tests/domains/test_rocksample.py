"""RockSample(n, k): hand-checked dynamics, the standard layout, the flat 12,545-state form, planning."""

import math
import random

import numpy as np
import pytest

from hybridsa.beliefs.categorical import CategoricalBelief
from hybridsa.beliefs.sparse_categorical import SparseCategoricalBelief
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
    make_rocksample_problem,
    rock_positions,
)
from hybridsa.planners.search.mcts import MCTS
from hybridsa.types import make_rngs
from tests.contracts import check_belief, check_planner


def cell(n, x, y):
    return y * n + x


def test_standard_layout_and_sizes():
    m, s0 = make_rocksample(7, 8)
    assert m.rocks[0] == (2, 0) and m.rocks[7] == (1, 6) and s0 == cell(7, 0, 3)
    assert (m.num_states, m.num_hidden, m.num_actions) == (50, 256, 13)
    m11, s11 = make_rocksample(11, 11)
    assert len(m11.rocks) == 11 and s11 == cell(11, 0, 5)
    rocks, start = rock_positions(5, 3, seed=4)
    assert rocks == rock_positions(5, 3, seed=4)[0] and len(set(rocks)) == 3 and start == (0, 2)


def test_legal_actions():
    m, s0 = make_rocksample(7, 8)
    assert WEST not in m.actions(s0) and SAMPLE not in m.actions(s0)
    assert set(range(5, 13)) <= set(m.actions(s0))
    rock1 = cell(7, 0, 1)
    assert SAMPLE in m.actions(rock1)
    assert NORTH not in m.actions(cell(7, 3, 6)) and SOUTH not in m.actions(cell(7, 3, 0))


def test_moves_exit_and_sampling_by_hand():
    m, _ = make_rocksample(7, 8)
    rng = random.Random(0)
    assert m.step(cell(7, 6, 2), 5, EAST, rng) == (m.exit, 5, 10.0, True, m.exit * 3 + NONE)
    assert m.step(cell(7, 2, 2), 5, NORTH, rng) == (cell(7, 2, 3), 5, 0.0, False, cell(7, 2, 3) * 3 + NONE)
    rock1 = cell(7, 0, 1)  # rock 1 is at (0, 1)
    good = 0b10
    assert m.step(rock1, good, SAMPLE, rng) == (rock1, 0, 10.0, False, rock1 * 3 + NONE)
    assert m.step(rock1, 0, SAMPLE, rng) == (rock1, 0, -10.0, False, rock1 * 3 + NONE)


def test_check_accuracy_by_hand():
    m, s0 = make_rocksample(7, 8)
    # rock 3 at (6, 3), robot at (0, 3): distance 6, eta = 2^(-6/20)
    acc = 0.5 * (1 + 2 ** (-6 / 20))
    outs = m.outcomes(s0, 1 << 3, 5 + 3)
    assert outs[0][0] == pytest.approx(acc) and outs[0][1][4] == s0 * 3 + GOOD
    assert outs[1][0] == pytest.approx(1 - acc) and outs[1][1][4] == s0 * 3 + BAD
    assert acc == pytest.approx(0.906126, abs=1e-6)  # 2^-0.3 = 0.812252


def test_belief_update_on_a_check():
    problem = make_rocksample_problem(7, 8)
    m, s0, b = problem.model, problem.initial_state, problem.prior
    check_belief(b, (s0, 5 + 3, s0, s0 * 3 + GOOD))
    post = b.update(s0, 5 + 3, s0, s0 * 3 + GOOD)
    acc = 0.5 * (1 + 2 ** (-6 / 20))
    good3 = np.array([(x >> 3) & 1 for x in range(256)], dtype=bool)
    assert post.probs[good3].sum() == pytest.approx(acc)
    assert post.log_evidence == pytest.approx(math.log(0.5))
    # sampling rock 1 when it was good: the posterior puts every mass on "rock 1 bad now"
    rock1 = cell(7, 0, 1)
    b1 = CategoricalBelief.uniform(256, m).update(rock1, SAMPLE, rock1, rock1 * 3 + NONE)
    assert b1.probs[[x for x in range(256) if (x >> 1) & 1]].sum() == 0.0


def test_classic_flat_form_is_sparse_and_consistent():
    m, s0 = make_rocksample(7, 8)
    flat, index = m.to_classic_pomdp()
    assert flat.num_hidden == 12545 and flat.num_observations == 3 and flat.num_actions == 13
    dense_bytes = 12545 * 13 * 12545 * 8
    assert flat.nbytes() < 20e6 and dense_bytes > 16e9
    # one check from the start: the flat model's row equals the generative outcomes
    x = 0b1000
    i = index[(s0, x)]
    outs = flat._build_row(i * 13 + 5 + 3)[0]
    assert [o[4] for o in outs] == [GOOD, BAD] or [o[4] for o in outs] == [BAD, GOOD]
    # exit from the east column is the terminal state
    j = index[(cell(7, 6, 0), x)]
    assert flat.step(0, j, EAST, random.Random(0))[1:4] == (12544, 10.0, True)
    prior = SparseCategoricalBelief.from_probs(
        np.bincount([index[(s0, x)] for x in range(256)], minlength=12545) / 256, flat
    )
    post = prior.update(0, 5 + 3, 0, GOOD)
    assert len(post.support) == 256 and post.log_evidence == pytest.approx(math.log(0.5))
    # and the flat 12,545-state POMDP plans: the engine takes it like any model
    res = MCTS(flat, max_depth=15, exploration=10.0, seed=0).plan(0, prior, 200)
    assert res.simulations == 200 and np.isfinite(res.value) and res.action in flat.actions(0)


def test_mcts_plans_rocksample_7_8():
    problem = make_rocksample_problem(7, 8, max_steps=5)
    m, s, b = problem.model, problem.initial_state, problem.prior
    planner = MCTS(m, max_depth=20, exploration=10.0, seed=0)
    check_planner(planner, s, b, m, simulations=100)
    np_rng, fast = make_rngs(1)
    x = problem.sample_hidden(np_rng)
    for _ in range(3):
        res = planner.plan(s, b, 300)
        assert res.action in m.actions(s) and np.isfinite(res.value)
        s2, x, _r, done, o = m.step(s, x, res.action, fast)
        b = b.update(s, res.action, s2, o)
        planner.advance(res.action, o)
        s = s2
        if done:
            break


def test_bad_rocks_refused():
    with pytest.raises(ValueError, match="distinct cells"):
        RockSample(3, [(0, 0), (0, 0)])
    with pytest.raises(ValueError, match="distinct cells"):
        RockSample(3, [(3, 0)])


def test_fast_step_equals_the_outcome_distribution():
    from hybridsa.models.outcome_model import OutcomeModel

    m, _ = make_rocksample(7, 8)
    for s in (0, 7, 21, 48):
        for x in (0, 0b10110101, 255):
            for a in m.actions(s):
                r1, r2 = random.Random(s * 1000 + x), random.Random(s * 1000 + x)
                for _ in range(5):  # same stream, same draws
                    assert m.step(s, x, a, r1) == OutcomeModel.step(m, s, x, a, r2)
