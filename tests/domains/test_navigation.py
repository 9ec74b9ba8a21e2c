import random

import numpy as np
import pytest

from hybridsa.domains.navigation import ATTEMPT, FAIL, HELP, TYPE_I, graph_robot, make_navigation_problem


def test_fixed_path_structure():
    p = make_navigation_problem("fixed", 4, map_seed=3)
    m = p.model
    assert m.K == 4 and m.num_actions == 5 and p.initial_state == (0, 0, 0, 0)
    for r in m.robots:
        assert r.num_states == 9 + 8 and r.model.is_terminal(8)
        assert r.stuck_states == frozenset(range(9, 17))


def test_type_one_and_two_recovery_by_hand():
    # one edge 0 -> 1 with robot success 0.6; fail state 2
    for kind, back in ((TYPE_I, 1), (2, 0)):
        r = graph_robot(2, 1, {(0, 0): (1, kind, 0.6)})
        m = r.model
        assert m.outcome_probs(0, 0, [0.5, 0.5]) == pytest.approx({1: 0.6, 2: 0.4})
        assert m.R[0, 0] == ATTEMPT and m.R[0, 1] == ATTEMPT + HELP
        assert m.outcome_rewards[(0, 0, 2)] == FAIL
        assert m.outcome_probs(2, 0, [0.5, 0.5]) == {2: 1.0}  # the robot alone cannot leave
        rescue = m.outcome_probs(2, 1, [1.0, 1.0])
        assert set(rescue) == {back, 2}
        assert rescue[back] == pytest.approx(0.95 if kind == TYPE_I else 0.9)


def test_grid_moves_and_random_maps_differ():
    p = make_navigation_problem("grid", 3, map_seed=0)
    q = make_navigation_problem("grid", 3, map_seed=1)
    assert p.initial_state != q.initial_state
    r = p.model.robots[0]
    corner_moves = r.auto_actions(0)
    assert corner_moves == (1, 2)  # from (0, 0): east and south only
    s2, _, rew, _done, _ = p.model.step(
        p.initial_state, [0.5, 0.5], p.model.actions(p.initial_state)[0], random.Random(0)
    )
    assert len(s2) == 3 and rew <= 3 * ATTEMPT + 1e-9


def test_hidden_theta_is_uniform():
    p = make_navigation_problem("fixed", 2, map_seed=0)
    xs = np.array([p.sample_hidden(np.random.default_rng(i)) for i in range(2000)])
    assert xs.shape == (2000, 2) and np.allclose(xs.mean(0), 0.5, atol=0.03)


def test_hidden_theta_differs_across_maps_for_the_same_episode_seed():
    # The eval loop gives every map the same episode seeds: θ must still differ from map to map
    # (otherwise a 25-map x 2-episode run meets only 2 humans), and be the same for the same map.
    def theta(map_seed, seed):
        p = make_navigation_problem("fixed", num_robots=2, map_seed=map_seed)
        return tuple(p.sample_hidden(np.random.default_rng([seed, 0])))

    per_map = {theta(m, 0) for m in range(10)}
    assert len(per_map) == 10
    assert theta(3, 1) == theta(3, 1) and theta(3, 1) != theta(3, 0)


def test_human_and_robot_ranges_are_configurable_and_checked():
    wide = {"P_I": [0.3, 1.0], "Q_II": [0.3, 1.0]}
    weak = {1: [0.3, 0.6], 2: [0.2, 0.5]}
    r = graph_robot(2, 1, {(0, 0): (1, TYPE_I, 0.6)}, human={**wide, "P_II": (0.3, 0.8)})
    assert r.model.outcome_probs(2, 1, [0.0, 0.0])[1] == pytest.approx(0.3)  # type-I rescue at θ_I = 0
    assert r.model.outcome_probs(2, 1, [1.0, 0.0])[1] == pytest.approx(1.0)
    p = make_navigation_problem("fixed", 4, map_seed=3, human=wide, robot=weak)
    for rb in p.model.robots:
        for s in range(8):
            ok = rb.model.outcome_probs(s, 0, [0.5, 0.5])[s + 1]
            assert 0.2 <= ok <= 0.6
    assert p.info["human"]["P_II"] == (0.3, 0.8)  # untouched keys keep the defaults
    with pytest.raises(ValueError, match="unknown navigation range"):
        make_navigation_problem("fixed", 2, human={"P_III": [0.1, 0.2]})
    with pytest.raises(ValueError, match="0 <= lo <= hi <= 1"):
        make_navigation_problem("fixed", 2, robot={1: [0.7, 0.3]})
