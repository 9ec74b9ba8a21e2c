"""θ-blind / clairvoyant baselines: exact evaluation, hand-computed on a one-step-to-goal HP²-MDP."""

from __future__ import annotations

import numpy as np
import pytest

from hybridsa.beliefs.bernstein import BernsteinPoly
from hybridsa.domains.grid5 import make_grid5_hard_problem, make_grid5_problem
from hybridsa.models.hppmdp import HPPMDP
from hybridsa.models.mdp import TabularMDP
from hybridsa.planners.baselines.theta_baselines import (
    ClairvoyantPlanner,
    ThetaBlindPlanner,
    best_blind_stationary,
    evaluate_policy,
    optimal_table,
    theta_grid,
    value_of_learning,
)
from hybridsa.runs.episodes import run_episode
from hybridsa.types import Problem

H = 10


def coin_problem(q: float = 0.4, horizon: int = H) -> Problem:
    """State 0 -> goal 1: action 0 succeeds with θ, action 1 with q; each try costs 1."""
    rows = {
        (0, 0): {1: BernsteinPoly([0.0, 1.0], "box", 1), 0: BernsteinPoly([1.0, 0.0], "box", 1)},
        (0, 1): {1: q, 0: 1.0 - q},
    }
    m = HPPMDP(2, 2, rows, {(0, 0): -1.0, (0, 1): -1.0}, domain="box", dim=1)
    return Problem(
        name="coin",
        model=m,
        prior=m.exact_belief(),
        initial_state=0,
        sample_hidden=lambda rng: [float(rng.random())],
        max_steps=horizon,
    )


def geometric_cost(p: float, h: int = H) -> float:
    """Expected tries of a success-with-p chain cut at h tries: sum_{k<h} (1-p)^k."""
    return sum((1 - p) ** k for k in range(h))


def test_evaluate_policy_matches_the_truncated_geometric_by_hand():
    T = np.zeros((2, 1, 2))
    T[0, 0] = [0.7, 0.3]
    T[1, 0, 1] = 1.0
    mdp = TabularMDP(T, np.array([[-1.0], [0.0]]), terminal=np.array([False, True]))
    r = evaluate_policy(mdp, np.zeros(2, int), 0, 5)
    assert r["return"] == pytest.approx(-geometric_cost(0.3, 5))
    assert r["p_timeout"] == pytest.approx(0.7**5)
    # the goal as a failure state: every finished run failed
    assert evaluate_policy(mdp, np.zeros(2, int), 0, 5, failure_states=[1])["p_fail"] == pytest.approx(1.0)


def test_time_indexed_policy_reads_rows_from_the_end():
    p = coin_problem()
    tab = optimal_table(p.model, [0.9], H)
    assert tab.shape == (H, 2) and np.all(tab[:, 0] == 0)
    # row 0 = one step to go: both actions cost exactly 1 (a tie, argmax takes action 0)
    assert np.all(optimal_table(p.model, [0.2], H)[1:, 0] == 1)
    with pytest.raises(ValueError, match="needs >= 10 rows"):
        evaluate_policy(p.model.mdp_at([0.5]), tab[:3], 0, H)


def test_prior_mean_blind_is_not_the_best_blind_policy():
    # Prior mean θ = 0.5 > q = 0.4, so the plug-in picks action 0, whose prior-expected cost is
    # E[sum_{k<H} (1-θ)^k] = sum_{k<H} 1/(k+1) = H_10 = 2.929; always action 1 costs 2.485.
    p = coin_problem()
    blind = ThetaBlindPlanner(p, "prior_mean")
    assert blind.plan(0).action == 0
    rng = np.random.default_rng(0)
    thetas = rng.random((400, 1))
    found = best_blind_stationary(p.model, thetas, 0, H, [np.array([0, 0])])
    assert found.policy[0] == 1
    assert -found.objective == pytest.approx(geometric_cost(0.4), abs=1e-9)


def test_value_of_learning_hand_computed():
    # clairvoyant cost = E[min over actions] = E[geometric_cost(max(θ, 0.4))]; blind prior-mean =
    # H_10.  Compare with a fine quadrature of the same integrals.
    p = coin_problem()
    r = value_of_learning(p, 1500, 0, np.random.default_rng(1))
    grid = (np.arange(20000) + 0.5) / 20000
    clair = np.mean([geometric_cost(max(t, 0.4)) for t in grid])
    assert r["policies"]["clairvoyant"]["cost"] == pytest.approx(clair, abs=4 * r["policies"]["clairvoyant"]["se"])
    assert r["policies"]["prior_mean"]["cost"] == pytest.approx(
        sum(1 / (k + 1) for k in range(H)), abs=4 * r["policies"]["prior_mean"]["se"]
    )
    assert r["value_of_learning"]["prior_mean"]["ratio"] > 0


def test_clairvoyant_planner_through_run_episode_uses_the_true_theta():
    p = coin_problem()
    seen = []

    class Spy(ClairvoyantPlanner):
        def observe_truth(self, x):
            seen.append(list(x))
            super().observe_truth(x)

    planner = Spy(p)
    res = run_episode(p, planner, None, seed=3)
    assert seen and all(s == pytest.approx(seen[0]) for s in seen)
    assert len(seen) == res.steps + 1  # once at the start, once after every step
    expected = 0 if seen[0][0] > 0.4 else 1
    planner.reset()
    assert planner.plan(0).action == expected


def test_clairvoyant_needs_the_truth_first():
    with pytest.raises(RuntimeError, match="observe_truth"):
        ClairvoyantPlanner(coin_problem()).plan(0)


def test_blind_planner_rejects_unknown_mode():
    with pytest.raises(ValueError, match="prior_mean"):
        ThetaBlindPlanner(coin_problem(), "oracle")


def test_theta_grid_shapes():
    assert theta_grid("box", 2, 3).shape == (9, 2)
    g = theta_grid("simplex", 3)
    assert g.shape == (7, 3) and np.allclose(g.sum(1), 1.0)


@pytest.mark.slow
def test_grid5_value_of_learning_small_and_hard_variant_large():
    rng = np.random.default_rng(0)
    base = value_of_learning(make_grid5_problem(), 40, 16, rng)
    hard = value_of_learning(make_grid5_hard_problem(), 40, 16, np.random.default_rng(0))
    best = min(v["ratio"] for v in base["value_of_learning"].values())
    best_hard = min(v["ratio"] for v in hard["value_of_learning"].values())
    assert best < 0.15  # measured 9.7 % (200 worlds)
    assert best_hard > 0.25  # measured ~40 %


def test_certainty_equivalent_follows_the_posterior_mean():
    from hybridsa.planners.baselines.theta_baselines import CertaintyEquivalentPlanner

    p = coin_problem()
    ce = CertaintyEquivalentPlanner(p)
    b = p.prior
    assert ce.plan(0, b).action == 0  # mean 0.5 > q = 0.4
    for _ in range(6):
        b = b.update(0, 0, 0)  # action 0 keeps failing: mean θ = 1/8
    assert ce.plan(0, b).action == 1


def test_blind_search_runs_at_the_first_plan_not_at_construction():
    p = coin_problem()
    blind = ThetaBlindPlanner(p, "stationary", num_draws=8, seed=5)
    assert blind.table is None  # building a config (e.g. to check it) costs nothing
    assert blind.plan(0).action in (0, 1) and blind.table is not None
    assert ThetaBlindPlanner(p, "stationary", num_draws=8, seed=5).table is blind.table  # solved once per model
