import random

import numpy as np
import pytest

from hybridsa.beliefs.bernstein import BernsteinPoly
from hybridsa.models.multirobot import JointSAModel, RobotSA
from hybridsa.planners.search.mcts import MCTS
from hybridsa.planners.solvers.autonomy import autonomy_values
from hybridsa.planners.solvers.exact import ExactSolver
from hybridsa.types import ModelError
from tests.contracts import check_belief, check_planner

lin = BernsteinPoly.linear


def one_task(p_robot, h0, h1, reward=1.0, name="r"):
    """s0 -> success s1 (+reward) / failure s2 (-reward); action 0 robot, 1 human (h0 + h1 θ)."""
    h = lin(h0, [h1])
    rows = {(0, 0): {1: p_robot, 2: 1 - p_robot}, (0, 1): {1: h, 2: 1 - h}}
    out = {(0, a, 1): reward for a in (0, 1)} | {(0, a, 2): -reward for a in (0, 1)}
    return RobotSA(3, 1, rows, {(0, 0): 0.0, (0, 1): 0.0}, out, name=name)


def test_robot_rows_may_not_depend_on_theta():
    h = lin(0.2, [0.5])
    with pytest.raises(ModelError, match="robot action 0 in state 0"):
        RobotSA(3, 1, {(0, 0): {1: h, 2: 1 - h}}, {(0, 0): 0.0})


def test_joint_actions_have_at_most_one_human():
    m = JointSAModel([one_task(0.5, 0.1, 0.9), one_task(0.6, 0.0, 1.0)])
    acts = m.actions((0, 0))
    assert m.num_actions == 3 and sorted(acts) == [0, 1, 2]
    assert [m.local_actions(a) for a in acts] == [(None, (0, 0)), (0, (1, 0)), (1, (0, 1))]
    # a finished robot cannot get the human
    assert sorted(m.actions((1, 0))) == [0, 2] and 1 not in m.actions((1, 0))


def test_joint_step_frequencies_follow_eq5():
    m = JointSAModel([one_task(0.5, 0.1, 0.9), one_task(0.6, 0.0, 1.0)])
    rng = random.Random(1)
    theta = [0.3]
    n, both = 40000, 0
    for _ in range(n):
        s2, _, _r, done, _ = m.step((0, 0), theta, m.encode(0, (0, 0)), rng)
        both += s2 == (1, 1)
        assert done
    # human on robot 1: 0.1 + 0.9 * 0.3 = 0.37; robot 2 alone: 0.6
    assert both / n == pytest.approx(0.37 * 0.6, abs=0.01)


def test_predictive_reward_and_likelihood():
    m = JointSAModel([one_task(0.5, 0.1, 0.9), one_task(0.6, 0.0, 1.0, reward=2.0)])
    b = m.exact_belief()
    a = m.encode(1, (0, 0))  # human to robot 2: success 0 + 1 θ, mean 0.5
    pred = {s2: p for s2, _, p in m.predictive((0, 0), a, b)}
    assert pred == pytest.approx({(1, 1): 0.25, (1, 2): 0.25, (2, 1): 0.25, (2, 2): 0.25})
    assert m.expected_reward((0, 0), a, b) == pytest.approx(0.0 + (2 * 0.5 - 2 * 0.5))
    post = b.update((0, 0), a, (2, 1))
    assert post.mean()[0] == pytest.approx(2 / 3)  # uniform x θ: Beta(2, 1)
    assert post.log_evidence == pytest.approx(np.log(0.5 * 0.5))  # robot 1 failed (0.5) x E[θ]
    check_belief(b, ((0, 0), a, (2, 1)))


def test_exact_solver_on_joint_model():
    # One decision: human to robot 1 gains 0.55*2-1=0.1 vs robot 0.0, human to robot 2 gains 0.
    m = JointSAModel([one_task(0.5, 0.1, 0.9), one_task(0.5, 0.0, 1.0)])
    sol = ExactSolver(m, (0, 0), m.exact_belief(), horizon=1)
    np.testing.assert_allclose(sol.q_values((0, 0), m.exact_belief(), 1), [0.0, 0.1, 0.0])


def test_autonomy_values_and_stuck_states():
    r = one_task(0.7, 0.1, 0.9)
    np.testing.assert_allclose(autonomy_values(r), [0.7 - 0.3, 0.0, 0.0])
    # a state only the human can leave is valued with the human's rescue at the prior mean
    h = lin(0.0, [1.0])
    rows = {(0, 0): {0: 1.0}, (0, 1): {1: h, 0: 1 - h}}
    stuck = RobotSA(2, 1, rows, {(0, 0): -2.0, (0, 1): -3.0})
    assert stuck.stuck_states == {0}
    assert autonomy_values(stuck)[0] == pytest.approx(-3.0 / 0.5)


def test_joint_bamcp_contract():
    m = JointSAModel([one_task(0.5, 0.1, 0.9), one_task(0.5, 0.0, 1.0)])
    res = check_planner(MCTS(m, max_depth=1, exploration=1.0), (0, 0), m.exact_belief(), m, simulations=3000)
    assert res.action == 1
