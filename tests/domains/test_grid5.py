import random

import numpy as np
import pytest

from hybridsa.domains.grid5 import EAST, NORTH, SOUTH, cell_id, make_grid5, make_grid5_problem
from hybridsa.models.hppmdp import particle_belief
from hybridsa.planners.search.goal_distance import GoalDistance, support_distances
from hybridsa.planners.search.mcts import MCTS, MCTSSettings
from hybridsa.planners.solvers.value_iteration import value_iteration
from hybridsa.types import ModelError
from tests.contracts import check_belief, check_planner


@pytest.fixture(scope="module")
def problem():
    return make_grid5_problem()


def test_worked_example_polynomials(problem):
    m = problem.model
    # Docstring: cell (2, 1), α_2 = 0.3, β_1 = 0.5, action east, θ = (0.5, 0.5).
    probs = m.outcome_probs(cell_id(2, 1), EAST, [0.5, 0.5])
    assert probs == pytest.approx(
        {cell_id(3, 1): 0.6375, cell_id(2, 0): 0.1125, cell_id(2, 2): 0.2125, cell_id(2, 1): 0.0375}
    )
    east = m.rows[(cell_id(2, 1), EAST)][cell_id(3, 1)]
    np.testing.assert_allclose(east.coeffs, [[1.0, 0.5], [0.7, 0.35]])
    for th in ([0, 0], [1, 1], [0.3, 0.9]):
        assert sum(m.outcome_probs(cell_id(2, 1), EAST, th).values()) == pytest.approx(1.0)


def test_reset_square_sends_back_to_start(problem):
    m = problem.model
    # From (3, 3) moving east, a counter-clockwise slip (north) enters the reset square (3, 4):
    # probability (1 - α_3 θ1) β_3 θ2 = 1 * 0.2 * 1 at θ = (0, 1); the observed state is the start.
    probs = m.outcome_probs(cell_id(3, 3), EAST, [0.0, 1.0])
    assert probs[cell_id(0, 0)] == pytest.approx(0.2)
    assert cell_id(3, 4) not in probs
    rng = random.Random(0)
    hits = sum(m.step(cell_id(3, 3), [0.0, 1.0], EAST, rng)[0] == 0 for _ in range(20000)) / 20000
    assert hits == pytest.approx(0.2, abs=0.01)
    s2, _, r, done, _ = m.step(cell_id(4, 3), [0.0, 0.0], NORTH, rng)  # deterministic at θ = 0
    assert (s2, r, done) == (cell_id(4, 4), -1.0, True)


def test_bad_local_parameter_is_named():
    with pytest.raises(ModelError, match=r"beta\[2\]"):
        make_grid5(beta=(0.1, 0.1, 1.5, 0.1, 0.1))
    with pytest.raises(ModelError, match="alpha needs 5"):
        make_grid5(alpha=(0.1, 0.2))


def test_best_route_depends_on_theta(problem):
    m = problem.model
    pol, val = {}, {}
    for th in ((0.0, 0.0), (1.0, 0.0), (0.0, 1.0)):
        res = value_iteration(m.mdp_at(th))
        pol[th], val[th] = int(res.policy[0]), res.V[0]
    assert val[(0.0, 0.0)] == pytest.approx(-8.0)  # deterministic: the 8-step shortest path
    assert pol[(1.0, 0.0)] == EAST and pol[(0.0, 1.0)] == SOUTH  # south exploits the eastward slip
    assert val[(1.0, 0.0)] < -10 and val[(0.0, 1.0)] < -10


def test_exact_posterior_by_hand(problem):
    post = problem.prior.update(cell_id(2, 1), EAST, cell_id(3, 1))
    # ∝ (1 - 0.3 θ1)(1 - 0.5 θ2): E θ1 = (1/2 - 0.1)/0.85, E θ2 = (1/2 - 1/6)/0.75.
    np.testing.assert_allclose(post.mean(), [0.4 / 0.85, (0.5 - 1 / 6) / 0.75])
    assert post.degree == (1, 1)


def test_belief_and_planner_contracts(problem):
    tr = (cell_id(2, 1), EAST, cell_id(2, 2))
    check_belief(problem.prior, tr)
    for kind in ("weighted", "filter"):
        check_belief(particle_belief(problem, kind, 300, seed=2), tr)
    planner = MCTS(problem.model, MCTSSettings(max_depth=30, exploration=5.0, seed=0), evaluator=GoalDistance())
    res = check_planner(planner, cell_id(0, 0), problem.prior, problem.model, simulations=2000)
    assert res.value < -8.0  # no plan beats the deterministic shortest path


def test_goal_distance_heuristic(problem):
    d = support_distances(problem.model)
    assert d[cell_id(0, 0)] == 8 and d[cell_id(4, 3)] == 1 and d[cell_id(4, 4)] == 0
    ev = GoalDistance()
    ev.bind(problem.model, 1.0, np.random.default_rng(0))
    assert ev.evaluate(cell_id(0, 0), None, 20, None) == -8.0
    assert ev.evaluate(cell_id(0, 0), None, 3, None) == -3.0  # truncated like a rollout
