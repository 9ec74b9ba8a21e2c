"""Fuzzing the model builders of every chapter: SO-SAS operators, cont-MOMDP drifts, multi-robot compositions."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from hybridsa.beliefs.bernstein import BernsteinPoly
from hybridsa.models.cont_momdp import ContMOMDP
from hybridsa.models.momdp import SOSAS, Operator, StateSpace
from hybridsa.models.multirobot import JointSAModel, RobotSA, joint_state
from hybridsa.types import ModelError

FAST = settings(max_examples=40, deadline=None)


@st.composite
def stochastic(draw, shape):
    raw = draw(arrays(np.float64, shape, elements=st.floats(0.0, 1.0)))
    raw[..., 0] += 1e-3
    return raw / raw.sum(axis=-1, keepdims=True)


def sosas(profile_models, active, dormant, S=3):
    space = StateSpace({"pos": tuple(range(S))})
    human = Operator("human", ("alert", "tired"), profile_models, active=active, dormant=dormant, human=True)
    auto = Operator("auto", ("auto",), np.eye(S)[None])
    return SOSAS(space, [human, auto], np.zeros((S, S)), 0, prior=[np.array([1.0, 0.0]), np.array([1.0])])


@FAST
@given(st.data())
def test_sosas_profile_models(data):
    S = 3
    P = data.draw(stochastic((2, S, S)))
    act, dor = data.draw(stochastic((2, 2))), data.draw(stochastic((2, 2)))
    sosas(P, act, dor).compile()  # valid: accepted
    j, s = data.draw(st.integers(0, 1)), data.draw(st.integers(0, S - 1))
    bad = P.copy()
    bad[j, s] *= 0.5
    with pytest.raises(ModelError, match=rf"operator 'human', profile '{('alert', 'tired')[j]}'.*row sums"):
        sosas(bad, act, dor)
    bad_dormant = dor.copy()
    bad_dormant[0, 0] = -0.1
    with pytest.raises(ModelError, match=r"operator 'human', dormant model"):
        sosas(P, act, bad_dormant)
    with pytest.raises(ModelError, match=r"operator 'human'.*shape"):
        sosas(P[:, :2, :2], act, dor)


@FAST
@given(st.data(), st.floats(-1.0, 1.0))
def test_cont_momdp_drifts(data, shift):
    K, A, S = 2, 1, 3
    H = data.draw(stochastic((K, A, S, S)))
    ok = {"human": H, "sigma": 0.1, "reward": np.zeros((S, S)), "initial_state": 0, "theta0": [1.0, 0.0]}
    ContMOMDP(drift_mean=[0.2, -0.2], **ok)
    if abs(shift) > 1e-6:
        with pytest.raises(ModelError, match="zero-sum subspace"):
            ContMOMDP(drift_mean=[0.2 + shift, -0.2], **ok)
    with pytest.raises(ModelError, match="sigma"):
        ContMOMDP(drift_mean=[0.0, 0.0], **dict(ok, sigma=-abs(shift) - 0.1))
    with pytest.raises(ModelError, match="simplex"):
        ContMOMDP(drift_mean=[0.0, 0.0], **dict(ok, theta0=[0.7, 0.7]))


def robot(name, p_robot=0.6):
    """One task: the robot succeeds with p_robot, the human with 0.1 + 0.9θ; success pays 1."""
    lin = BernsteinPoly.linear
    rows = {(0, 0): {1: p_robot, 2: 1 - p_robot}, (0, 1): {1: lin(0.1, [0.9]), 2: lin(0.9, [-0.9])}}
    return RobotSA(3, 1, rows, {(0, 0): 0.0, (0, 1): 0.0}, {(0, 0, 1): 1.0, (0, 1, 1): 1.0}, name=name)


def test_multirobot_compositions():
    a, b = robot("r1"), robot("r2")
    model = JointSAModel([a, b])
    assert model.K == 2
    with pytest.raises(ModelError, match="at least one robot"):
        JointSAModel([])
    with pytest.raises(ModelError, match="2 start states for 3 robots|start states"):
        joint_state([a, b, a], [0, 0])
    with pytest.raises(ModelError, match="r2: start state 7 outside"):
        joint_state([a, b], [0, 7])
    lin = BernsteinPoly.linear
    with pytest.raises(ModelError, match="depends on θ"):  # the robot's own success must be known
        RobotSA(3, 1, {(0, 0): {1: lin(0.1, [0.9]), 2: lin(0.9, [-0.9])}}, {(0, 0): 0.0}, {}, name="r")
    with pytest.raises(ModelError):  # a human row that does not sum to 1
        RobotSA(
            3,
            1,
            {(0, 0): {1: 1.0}, (0, 1): {1: lin(0.1, [0.9]), 2: lin(0.8, [-0.9])}},
            {(0, 0): 0.0, (0, 1): 0.0},
            {},
            name="r",
        )
