"""θ-free value leaves (hybridsa/planners/search/value_leaf.py): what each table is, and the factory."""

from __future__ import annotations

import numpy as np
import pytest

from hybridsa.domains.grid5 import make_grid5_hard_problem
from hybridsa.planners.search.evaluators import ValueTable
from hybridsa.planners.search.mcts import MCTSSettings
from hybridsa.planners.search.value_leaf import mcts_value_leaf, theta_free_values
from hybridsa.planners.solvers.value_iteration import value_iteration


@pytest.fixture(scope="module")
def problem():
    return make_grid5_hard_problem(max_steps=30)


def test_prior_mean_leaf_is_value_iteration_at_the_prior_mean(problem):
    V = theta_free_values(problem, "prior_mean")
    ref = value_iteration(problem.model.mdp_at(np.asarray(problem.prior.mean(), dtype=float))).V
    np.testing.assert_allclose(V, ref)
    assert theta_free_values(problem, "prior_mean") is V  # memoised per model
    with pytest.raises(ValueError):
        V[0] = 1.0  # read-only: shared by every planner of the run


def test_blind_policy_value_never_beats_full_information(problem):
    # A θ-independent policy averaged over the draws cannot do better than knowing θ in each draw
    # (the same draws: same num_draws and seed).
    blind = theta_free_values(problem, "blind_policy", num_draws=16, seed=3)
    clair = theta_free_values(problem, "mean_clairvoyant", num_draws=16, seed=3)
    assert blind.shape == clair.shape == (problem.model.num_states,)
    assert np.all(blind <= clair + 1e-9)
    s0 = problem.initial_state
    assert clair[s0] < 0 and blind[s0] < clair[s0]  # on grid5_hard learning θ is worth something


def test_factory_builds_a_value_table_leaf_and_refuses_another(problem):
    planner = mcts_value_leaf(problem, 0, MCTSSettings(max_depth=10, exploration=5.0), backend="python")
    assert type(planner.evaluator) is ValueTable
    res = planner.plan(problem.initial_state, problem.prior, 200)
    assert res.action in problem.model.actions(problem.initial_state)
    with pytest.raises(ValueError, match="builds its own leaf"):
        mcts_value_leaf(problem, 0, MCTSSettings(), evaluator=object())
    with pytest.raises(ValueError, match="leaf must be one of"):
        theta_free_values(problem, "rollout")
