"""Tag: the 29-cell map, hand-checked opponent moves and rewards, the flat form, planning."""

import random

import numpy as np
import pytest

from hybridsa.domains.tag import EAST, NORTH, TAG, WEST, Tag, make_tag_problem
from hybridsa.planners.search.mcts import MCTS
from tests.contracts import check_belief, check_planner


def test_map_has_29_cells():
    m = Tag()
    assert m.num_states == m.num_hidden == 29
    assert m.cells[:10] == [(c, 0) for c in range(10)] and m.cells[20:23] == [(5, 2), (6, 2), (7, 2)]
    assert m.index[(7, 4)] == 28


def test_opponent_moves_by_hand():
    m = Tag()
    robot, opp = m.index[(0, 0)], m.index[(3, 0)]
    # same row: north and south both "away" (0.2 each; south is a wall -> stay);
    # robot to the west: east gets the whole 0.4 of its axis
    dist = {c: p for p, c in m.opponent_moves(robot, opp)}
    assert dist == pytest.approx({opp: 0.2 + 0.2, m.index[(3, 1)]: 0.2, m.index[(4, 0)]: 0.4})
    # in the room's top corner with the robot below-left: north and east are walls
    dist = {c: p for p, c in m.opponent_moves(m.index[(5, 2)], m.index[(7, 4)])}
    assert dist == pytest.approx({m.index[(7, 4)]: 1.0})


def test_rewards_and_observations_by_hand():
    m = Tag()
    rng = random.Random(0)
    s = m.index[(2, 1)]
    assert m.step(s, s, TAG, rng) == (s, s, 10.0, True, s * 2 + 1)
    s2, x2, r, done, o = m.step(s, m.index[(9, 0)], TAG, rng)
    assert (s2, r, done) == (s, -10.0, False) and o == s * 2 + (x2 == s)
    s2, _, r, done, o = m.step(s, m.index[(9, 0)], EAST, rng)
    assert s2 == m.index[(3, 1)] and r == -1.0 and not done and o // 2 == s2
    assert m.step(m.index[(0, 1)], m.index[(9, 0)], WEST, rng)[0] == m.index[(0, 1)]  # wall
    assert m.step(m.index[(1, 1)], m.index[(9, 0)], NORTH, rng)[0] == m.index[(1, 1)]  # wall


def test_belief_and_planner_contracts():
    problem = make_tag_problem()
    m, s, b = problem.model, problem.initial_state, problem.prior
    check_belief(b, (s, EAST, m.index[(1, 0)], m.index[(1, 0)] * 2))
    post = b.update(s, EAST, m.index[(1, 0)], m.index[(1, 0)] * 2)
    assert post.probs[m.index[(1, 0)]] == 0.0  # not seen there
    np.testing.assert_allclose(post.probs.sum(), 1.0)
    res = check_planner(MCTS(m, max_depth=15, exploration=10.0), s, b, m, simulations=200)
    assert res.action in m.actions(s)


def test_flat_form():
    flat, _index = Tag().to_sparse_pomdp()
    assert flat.num_hidden == 29 * 29 + 1 and flat.num_observations == 58
    assert flat.terminal_hidden[-1] and flat.terminal_hidden.sum() == 1


def test_six_decimal_tag_file_loads_with_a_warning(tmp_path):
    """Published files round to 6 decimals (rows sum to 1 +- 1e-6): the reader accepts them."""
    import scipy.sparse as sp

    from hybridsa.io import read_pomdp, write_pomdp
    from hybridsa.models.sparse_pomdp import SparsePOMDP

    flat, _ = Tag(move_away=2 / 3).to_sparse_pomdp()  # sixths and twelfths: 6 decimals cannot hold them
    T6 = flat.T.copy()
    T6.data = np.round(T6.data, 6)
    off = np.abs(np.asarray(T6.sum(axis=1)).ravel() - 1).max()
    assert 1e-9 < off <= 2e-6  # the classic files' situation: refused at a 1e-9 tolerance
    rounded = SparsePOMDP.__new__(SparsePOMDP)
    rounded.__dict__.update(flat.__dict__)
    rounded.T = sp.csr_matrix(T6)
    path = write_pomdp(tmp_path / "tag6.pomdp", rounded)
    with pytest.warns(UserWarning, match="renormalised"):
        pf = read_pomdp(path, form="sparse")
    assert pf.model.num_hidden == 842
    np.testing.assert_allclose(pf.model.T.toarray(), flat.T.toarray(), atol=2e-6)
