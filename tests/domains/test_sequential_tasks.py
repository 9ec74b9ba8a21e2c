import numpy as np
import pytest

from hybridsa.domains.sequential_tasks import HIGH, LOW, PLAIN, make_sequential_problem, task_list
from hybridsa.planners.solvers.autonomy import autonomy_values
from hybridsa.planners.solvers.exact import ExactSolver


def test_task_mix_follows_the_seed():
    r1, r2 = task_list(0, 10), task_list(1, 10)
    assert sum(t is LOW for t in r1) == 8 and sum(t is PLAIN for t in r1) == 2
    assert sum(t is HIGH for t in r2) == 2 and sum(t is PLAIN for t in r2) == 8
    assert (LOW.human0, LOW.human1, HIGH.human0, HIGH.human1) == (0.1, 0.9, 0.05, 0.8)


def test_problem_shape_and_autonomy_value():
    p = make_sequential_problem(2, 10)
    assert p.initial_state == (0, 0) and p.max_steps == 10 and p.finite_horizon
    # robot alone: 8 low tasks (0.6: +0.02 each) + 2 plain (0.7: +0.04 each)
    assert autonomy_values(p.model.robots[0])[0] == pytest.approx(8 * 0.02 + 2 * 0.04)
    assert autonomy_values(p.model.robots[1])[0] == pytest.approx(8 * 0.04 + 2 * 0.0)
    assert p.model.is_terminal((20, 21)) and not p.model.is_terminal((20, 3))


@pytest.mark.parametrize("K,N", [(1, 6), (2, 3)])
def test_exact_solver_instances_beat_autonomy(K, N):
    p = make_sequential_problem(K, N)
    sol = ExactSolver(p.model, p.initial_state, p.prior, p.max_steps)
    alone = sum(autonomy_values(r)[0] for r in p.model.robots)
    assert sol.num_entries < 5000
    assert sol.value >= alone - 1e-12
    if K == 2:  # exploring the human on robot 1 pays on robot 2's high-reward task
        assert sol.value > alone + 0.05


def test_one_task_exact_value_by_hand():
    p = make_sequential_problem(1, 1)  # one low task: robot 0.6 -> 0.1(0.6-0.4); human mean 0.55
    sol = ExactSolver(p.model, p.initial_state, p.prior, 1)
    np.testing.assert_allclose(sol.q_values(p.initial_state, p.prior, 1), [0.02, 0.01], atol=1e-12)
