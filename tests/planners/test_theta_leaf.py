"""The sampled-θ leaf (hybridsa/planners/search/theta_leaf.py): interpolation, both engines, and the search it drives."""

from __future__ import annotations

import numpy as np
import pytest

from hybridsa.domains.grid5 import make_grid5_problem
from hybridsa.planners.search.compiled.evaluators import grid_value
from hybridsa.planners.search.mcts import MCTSSettings
from hybridsa.planners.search.theta_leaf import grid_interpolate, grid_points, mcts_theta_leaf, theta_grid_values
from hybridsa.planners.solvers.value_iteration import finite_horizon


@pytest.mark.parametrize("dim", [1, 2, 3])
def test_the_kernel_and_python_interpolations_agree_and_are_exact_on_multilinear_functions(dim):
    rng = np.random.default_rng(dim)
    g = 4
    pts = grid_points(dim, g)
    coef = rng.normal(size=(3, dim + 1))
    # a function linear in each coordinate: multilinear interpolation reproduces it everywhere
    values = np.stack([c[0] + pts @ c[1:] for c in coef])
    for _ in range(20):
        th = rng.random(dim)
        for s in range(3):
            want = coef[s, 0] + th @ coef[s, 1:]
            assert abs(grid_interpolate(values, s, th) - want) < 1e-12
            assert abs(grid_value(values, s, th) - want) < 1e-12
    # a perturbed grid point is seen (the control: the check can fail)
    bad = values.copy()
    bad[0, 1] += 1.0
    assert abs(grid_value(bad, 0, pts[1]) - grid_value(values, 0, pts[1]) - 1.0) < 1e-12


def test_grid_values_are_the_optimal_values_at_the_grid_points():
    """Grid5-hard's corners have improper policies (infinite-horizon value iteration fails there): the step limit's
    values are defined everywhere."""
    from hydra.utils import instantiate

    from hybridsa.experiments.smoke import compose_experiment

    problem = instantiate(compose_experiment("ch5_grid5_hard").domain.factory)
    V = theta_grid_values(problem, 3)
    pts = grid_points(problem.model.dim, 3)
    k = len(pts) // 2
    H = problem.max_steps
    np.testing.assert_allclose(V[:, k], finite_horizon(problem.model.mdp_at(pts[k]), H).V[H])
    th = pts[k]
    s = problem.initial_state
    assert abs(grid_interpolate(V, s, th) - V[s, k]) < 1e-12


@pytest.mark.parametrize("backend", ["python", "compiled"])
def test_the_search_runs_on_both_engines(backend):
    problem = make_grid5_problem()
    planner = mcts_theta_leaf(problem, seed=0, settings=MCTSSettings(max_depth=10, exploration=2.0), backend=backend)
    res = planner.plan(problem.initial_state, problem.prior, 300)
    assert res.simulations == 300 and np.isfinite(res.value)
    assert res.info.get("engine", "python") == ("compiled" if backend == "compiled" else "python")


def test_bad_grid_settings_are_refused():
    problem = make_grid5_problem()
    with pytest.raises(ValueError, match="points_per_axis must be >= 2"):
        theta_grid_values(problem, 1)
    from hybridsa.domains.sa_mixture import make_sa_simplex_problem

    with pytest.raises(ValueError, match="simplex"):
        theta_grid_values(make_sa_simplex_problem(), 3)
    with pytest.raises(ValueError, match="builds its own leaf"):
        mcts_theta_leaf(problem, seed=0, settings=MCTSSettings(), evaluator=object())
