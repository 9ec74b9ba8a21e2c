import random

import numpy as np
import pytest

from hybridsa.beliefs.bernstein import BernsteinPoly, FactoredPoly
from hybridsa.models.hppmdp import HPPMDP
from hybridsa.planners.search.mcts import MCTS
from hybridsa.planners.solvers.exact import ExactSolver
from hybridsa.types import ModelError
from tests.contracts import check_belief, check_planner

lin = BernsteinPoly.linear


def one_task_model():
    """s0 -> success (s1, +10) w.p. 0.1 + 0.9θ0 (human) or 0.5 (robot); failure s2 (-1)."""
    rows = {
        (0, 0): {1: lin(0.1, [0.9, 0.0]), 2: lin(0.9, [-0.9, 0.0])},
        (0, 1): {1: 0.5, 2: 0.5},
    }
    return HPPMDP(
        3,
        2,
        rows,
        rewards={(0, 0): 0.0, (0, 1): 0.0},
        outcome_rewards={(0, 0, 1): 10.0, (0, 1, 1): 10.0, (0, 0, 2): -1.0, (0, 1, 2): -1.0},
        domain="box",
        dim=2,
    )


def test_step_frequencies_match_polynomials():
    m = one_task_model()
    rng = random.Random(0)
    theta = [0.7, 0.2]
    hits = sum(m.step(0, theta, 0, rng)[0] == 1 for _ in range(40000)) / 40000
    assert hits == pytest.approx(0.1 + 0.9 * 0.7, abs=0.01)
    assert m.step(0, theta, 0, rng)[3] is True  # both successors are absorbing
    assert m.outcome_probs(0, 0, theta) == pytest.approx({1: 0.73, 2: 0.27})


def test_row_not_summing_to_one_is_refused():
    rows = {(0, 0): {1: lin(0.1, [0.9]), 2: lin(0.8, [-0.9])}}
    with pytest.raises(ModelError, match=r"\(0, 0\)"):
        HPPMDP(3, 1, rows, rewards=np.zeros((3, 1)), dim=1)


def test_probability_outside_unit_interval_is_refused():
    rows = {(0, 0): {1: lin(-0.2, [1.2]), 2: lin(1.2, [-1.2])}}
    with pytest.raises(ModelError):
        HPPMDP(3, 1, rows, rewards=np.zeros((3, 1)), dim=1)


def test_exact_belief_update_and_contract():
    m = one_task_model()
    b = m.exact_belief()
    check_belief(b, (0, 0, 1))
    post = b.update(0, 0, 1)
    # Uniform prior x (0.1 + 0.9θ0): mean θ0 = ∫θ(0.1+0.9θ)/∫(0.1+0.9θ) = (0.05+0.3)/(0.1+0.45)
    assert post.mean()[0] == pytest.approx((0.05 + 0.3) / 0.55)
    assert post.mean()[1] == pytest.approx(0.5)
    for kind in ("weighted", "filter"):
        check_belief(m.particle_belief(kind, 500, seed=1), (0, 0, 1))


def test_exact_solver_on_one_task():
    m = one_task_model()
    solver = ExactSolver(m, 0, m.exact_belief(), horizon=1)
    # Human: E[success] = 0.1 + 0.9 * 0.5 = 0.55 -> 0.55*10 - 0.45 = 5.05 ; robot: 0.5*10 - 0.5 = 4.5
    np.testing.assert_allclose(solver.q_values(0, m.exact_belief(), 1), [5.05, 4.5])


def test_bamcp_contract_and_choice():
    m = one_task_model()
    res = check_planner(MCTS(m, max_depth=2, exploration=5.0), 0, m.exact_belief(), m, simulations=3000)
    assert res.action == 0


def test_factored_rows_validate():
    f = FactoredPoly({(0,): lin(1.0, [-0.3]), (1,): lin(1.0, [-0.6])}, 2)  # (1-0.3θh)(1-0.6θv)
    rest = BernsteinPoly.constant(1.0, "box", 2) - f.to_dense()
    m = HPPMDP(2, 1, {(0, 0): {0: f, 1: rest}}, rewards=np.zeros((2, 1)), dim=2, groups=[[0], [1]])
    assert m.outcome_probs(0, 0, [0.5, 0.5])[0] == pytest.approx(0.85 * 0.7)


def test_mdp_at_known_theta():
    m = one_task_model()
    mdp = m.mdp_at([0.5, 0.0])
    np.testing.assert_allclose(mdp.T[0, 0, [1, 2]], [0.55, 0.45])
    np.testing.assert_allclose(mdp.T[0, 1, [1, 2]], [0.5, 0.5])
    # outcome rewards folded in as expectations: 0.55 * 10 - 0.45 * 1
    assert mdp.R[0, 0] == pytest.approx(5.05)
    assert mdp.terminal.tolist() == [False, True, True]
