import numpy as np
import pytest

from hybridsa.models.mdp import TabularMDP
from hybridsa.planners.solvers.value_iteration import finite_horizon, value_iteration


def two_state(discount=0.9):
    # s0: "stay" (+1, loop) or "go" (0, to s1); s1: +2 forever.
    T = np.zeros((2, 2, 2))
    T[0, 0, 0] = T[0, 1, 1] = 1.0
    T[1, :, 1] = 1.0
    return TabularMDP(T, [[1.0, 0.0], [2.0, 2.0]], discount=discount)


def test_discounted_values_by_hand():
    res = value_iteration(two_state())
    # V(s1) = 2 / (1 - 0.9) = 20; V(s0) = max(1 + 0.9 V(s0) -> 10, 0.9 * 20 = 18) = 18.
    np.testing.assert_allclose(res.V, [18.0, 20.0], atol=1e-8)
    assert res.policy[0] == 1


def test_ssp_with_absorbing_goal_by_hand():
    # s0 --a0 (cost 1)--> s1 w.p. 0.5, else stays; s0 --a1 (cost 4)--> goal; s1 --(cost 1)--> goal.
    T = np.zeros((3, 2, 3))
    T[0, 0, [0, 1]] = 0.5
    T[0, 1, 2] = 1.0
    T[1, :, 2] = 1.0
    T[2, :, 2] = 1.0
    R = np.array([[-1.0, -4.0], [-1.0, -1.0], [0.0, 0.0]])
    res = value_iteration(TabularMDP(T, R, discount=1.0, terminal=[2]))
    # V1 = -1; V0 = -1 + 0.5 V1 + 0.5 V0  =>  V0 = -3 (better than -4).
    np.testing.assert_allclose(res.V, [-3.0, -1.0, 0.0], atol=1e-8)
    assert res.policy[0] == 0


def test_improper_ssp_raises_clear_error():
    T = np.zeros((1, 1, 1))
    T[0, 0, 0] = 1.0
    with pytest.raises(RuntimeError, match="proper"):
        value_iteration(TabularMDP(T, [[1.0]], discount=1.0), max_iterations=50)


def test_finite_horizon_by_hand():
    res = finite_horizon(two_state(), horizon=2)
    np.testing.assert_allclose(res.V[1], [1.0, 2.0])
    # V2(s0) = max(1 + 0.9*1, 0 + 0.9*2) = 1.9 ; V2(s1) = 2 + 0.9*2 = 3.8
    np.testing.assert_allclose(res.V[2], [1.9, 3.8])
    assert res.policy[1, 0] == 0 and res.policy[0, 0] == 0


def test_finite_horizon_approaches_infinite():
    mdp = two_state()
    np.testing.assert_allclose(finite_horizon(mdp, 400).V[-1], value_iteration(mdp).V, atol=1e-6)
