import numpy as np
import pytest

from hybridsa.beliefs.bernstein import BernsteinPoly
from hybridsa.domains.navigation import make_navigation_problem
from hybridsa.models.multirobot import JointSAModel, RobotSA
from hybridsa.planners.baselines.policies import PolicyPlanner
from hybridsa.planners.baselines.whittle import WhittlePolicy, whittle_indices


def one_task(p_robot, h0, h1, reward=1.0, help_cost=0.0):
    h = BernsteinPoly.linear(h0, [h1])
    rows = {(0, 0): {1: p_robot, 2: 1 - p_robot}, (0, 1): {1: h, 2: 1 - h}}
    out = {(0, a, 1): reward for a in (0, 1)} | {(0, a, 2): -reward for a in (0, 1)}
    return RobotSA(3, 1, rows, {(0, 0): 0.0, (0, 1): -help_cost}, out)


def test_index_is_the_indifference_cost():
    # One task: Q_h - Q_r = 2 (p_h - p_r) - lambda, so W = 2 (0.55 - 0.2) = 0.7 at the prior mean.
    W = whittle_indices(one_task(0.2, 0.1, 0.9), [0.5], lambda_max=2.0, grid=401)
    assert W[0] == pytest.approx(0.7, abs=1e-9)
    W = whittle_indices(one_task(0.9, 0.0, 1.0), [0.5])
    assert W[0] == pytest.approx(2 * (0.5 - 0.9))  # negative: the robot is better even for free
    assert W[1] == -np.inf  # terminal


def test_highest_positive_index_gets_the_human():
    m = JointSAModel([one_task(0.4, 0.1, 0.9), one_task(0.2, 0.1, 0.9), one_task(0.9, 0.1, 0.9)])
    pol = WhittlePolicy(m)
    assert m.local_actions(pol.act((0, 0, 0))) == (1, (0, 1, 0))
    assert m.local_actions(pol.act((1, 1, 0))) == (None, (0, 0, 0))  # only robot 3 left: index < 0
    res = PolicyPlanner(m, pol).plan((0, 1, 0), m.exact_belief())
    assert res.action in m.actions((0, 1, 0)) and m.local_actions(res.action) == (0, (1, 0, 0))


def test_navigation_indices_prefer_rescues_and_are_cached():
    p = make_navigation_problem("fixed", 4, map_seed=2)
    pol = WhittlePolicy(p.model)
    r, W = p.model.robots[0], pol.indices[0]
    assert all(W[f] > 0 for f in r.stuck_states)  # a stuck robot always needs the human
    assert WhittlePolicy(p.model).indices is pol.indices  # offline tables computed once per model
