"""The three simplex HP²-MDPs of issue #17: weather (Ex.2), sa_simplex (§5.2), lincomb_41 (§4.1)."""

from __future__ import annotations

import numpy as np
import pytest

from hybridsa.beliefs.bernstein import BernsteinPoly
from hybridsa.domains import weather
from hybridsa.domains.sa_mixture import (
    H_FAIL,
    H_OK,
    HUMAN,
    LINCOMB_TRUE,
    READY,
    ROBOT,
    TaskChain,
    lincomb_sosas,
    make_lincomb_problem,
    make_sa_simplex_problem,
)
from hybridsa.models.mixture import mixture_hppmdp
from hybridsa.planners.baselines.theta_baselines import optimal_table
from hybridsa.types import ModelError


def run_posterior(problem, theta, steps, seed, policy=None):
    """Condition the exact prior on ``steps`` transitions simulated at ``theta`` (random actions)."""
    rng = np.random.default_rng(seed)
    m, b, s = problem.model, problem.prior, problem.initial_state
    for _ in range(steps):
        if m.is_terminal(s):
            s = problem.initial_state
        acts = m.actions(s)
        a = acts[rng.integers(len(acts))] if policy is None else policy(s)
        probs = m.outcome_probs(s, a, theta)
        outs, p = list(probs), np.maximum(np.array(list(probs.values())), 0)
        s2 = outs[rng.choice(len(outs), p=p / p.sum())]
        b = b.update(s, a, s2)
        s = s2
    return b


# ---------------------------------------------------------------- mixture builder
def test_mixture_rows_are_linear_on_the_simplex_and_constant_when_shared():
    T1, T2 = np.zeros((2, 2, 2)), np.zeros((2, 2, 2))
    T1[0, 0] = [0.2, 0.8]
    T2[0, 0] = [0.6, 0.4]
    T1[0, 1] = T2[0, 1] = [0.5, 0.5]  # shared: θ-free
    T1[1, :, 1] = T2[1, :, 1] = 1.0
    m = mixture_hppmdp([T1, T2], -np.ones((2, 2)), terminal=[False, True])
    assert m.domain == "simplex" and m.dim == 2
    p = m.rows[(0, 0)][1]
    assert isinstance(p, BernsteinPoly)
    assert float(p(np.array([0.25, 0.75]))) == pytest.approx(0.25 * 0.8 + 0.75 * 0.4)
    assert m.outcome_probs(0, 1, [0.9, 0.1]) == pytest.approx({0: 0.5, 1: 0.5})
    b = m.exact_belief().update(0, 1, 1)
    assert b.mean() == pytest.approx([0.5, 0.5])  # a shared row carries no information
    bad = T2.copy()
    bad[0, 0] = [0.6, 0.6]
    with pytest.raises(ModelError, match=r"component 1: row \(s=0, a=0\)"):
        mixture_hppmdp([T1, bad], -np.ones((2, 2)), terminal=[False, True])
    with pytest.raises(ModelError, match="at least 2"):
        mixture_hppmdp([T1], -np.ones((2, 2)))


# ---------------------------------------------------------------- weather (Ex. 2)
def test_weather_outcomes_by_hand():
    assert weather.terrain(2, 0) == "dirt" and weather.terrain(0, 2) == "slope" and weather.terrain(0, 0) == "road"
    assert weather.move_outcomes("wet", 2, 0, 1) == pytest.approx({(3, 0): 0.3, (2, 0): 0.7})
    # frozen slope going north from (0, 2): 0.3 up, 0.5 slide back to (0, 1), 0.2 stay
    assert weather.move_outcomes("frozen", 0, 2, 0) == pytest.approx({(0, 3): 0.3, (0, 1): 0.5, (0, 2): 0.2})
    # frozen road overshoot east from the start: (2, 0) with 0.2
    assert weather.move_outcomes("frozen", 0, 0, 1)[(2, 0)] == pytest.approx(0.2)
    assert weather.move_outcomes("dry", 0, 1, 1) == pytest.approx({(0, 1): 1.0})  # into the lake: stays
    for T in weather.weather_mdps():
        assert np.allclose(T.sum(-1), 1.0)


def test_weather_best_route_flips_between_wet_and_frozen():
    p = weather.make_weather_problem()
    first = {}
    for name, th in (("wet", [0.0, 1.0, 0.0]), ("frozen", [0.0, 0.0, 1.0])):
        first[name] = optimal_table(p.model, th, p.max_steps)[-1, p.initial_state]
    assert first["wet"] == 0  # north: the slope, dry of mud
    assert first["frozen"] == 1  # east: the dirt track, no ice


@pytest.mark.parametrize("theta", [(0.6, 0.3, 0.1), (0.1, 0.2, 0.7)])
def test_weather_posterior_concentrates_at_the_true_theta(theta):
    p = weather.make_weather_problem()
    b = run_posterior(p, theta, 300, seed=1)
    sd0, sd = np.sqrt(p.prior.var()), np.sqrt(b.var())
    assert b.domain == "simplex"
    # Weather moves are weakly informative (dry 0.95 vs wet 0.8 progress), so 300 steps shrink
    # the posterior by about half; the truth must sit well inside it.
    assert np.all(sd < 0.7 * sd0)
    assert np.all(np.abs(b.mean() - theta) < 3 * sd)


# ---------------------------------------------------------------- sa_simplex (§5.2)
def test_sa_simplex_rows_by_hand_and_robot_is_theta_free():
    p = make_sa_simplex_problem()
    th = [0.2, 0.5, 0.3]
    # task 0 is type 0 (fine): human success 0.2*0.95 + 0.5*0.4 + 0.3*0.9 = 0.66
    probs = p.model.outcome_probs(0, HUMAN, th)
    assert probs[4 * 1 + H_OK] == pytest.approx(0.66) and probs[H_FAIL] == pytest.approx(0.34)
    assert p.model.outcome_rewards[(0, HUMAN, H_FAIL)] == -2.0
    b = p.prior.update(0, ROBOT, 4 + 3)
    assert b.mean() == pytest.approx([1 / 3] * 3)


def test_sa_simplex_posterior_concentrates_at_the_true_theta():
    theta = np.array([0.2, 0.5, 0.3])
    p = make_sa_simplex_problem(task_types=(0, 1) * 40, max_steps=400)
    b = run_posterior(p, theta, 350, seed=2, policy=lambda s: HUMAN)
    assert np.abs(b.mean() - theta).max() < 0.15


def test_task_chain_rejects_bad_input():
    with pytest.raises(ModelError, match="robot_success needs 2"):
        TaskChain([[0.5, 0.5]], [0, 1], [0.9])
    with pytest.raises(ModelError, match="task type 3"):
        TaskChain([[0.5, 0.5]], [0, 3], [0.9, 0.9])
    with pytest.raises(ModelError, match=r"human_success must lie in \[0, 1\]"):
        TaskChain([[1.5, 0.5]], [0], [0.9, 0.9])


# ---------------------------------------------------------------- lincomb_41 (§4.1)
def test_lincomb_reproduces_the_seeds_numbers():
    sosas = lincomb_sosas(num_tasks=2)
    prob = make_lincomb_problem(num_tasks=2)
    b0 = sosas.prior_belief()
    pred = {s2: p for s2, _, p in sosas.predictive(READY, HUMAN, b0)}
    assert pred[H_FAIL] == pytest.approx(0.5)
    b1 = b0.update(READY, HUMAN, H_FAIL)
    assert b1.probs == pytest.approx([0.1, 0.9])  # seed: B(1) = 0.1, B(2) = 0.9
    pred1 = {s2: p for s2, _, p in sosas.predictive(H_FAIL, HUMAN, b1)}
    assert pred1[H_FAIL] == pytest.approx(0.82)  # seed: 0.82
    assert prob.model.outcome_probs(READY, HUMAN, LINCOMB_TRUE)[H_FAIL] == pytest.approx(0.4)  # seed: 0.4
    # the simplex model's predictive after the same failure is a mixture, not a collapse
    s1 = prob.prior.update(READY, HUMAN, H_FAIL)
    assert prob.model.predictive(H_FAIL, HUMAN, s1)[0][2] == pytest.approx(0.1 * s1.mean()[0] + 0.9 * s1.mean()[1])


def test_lincomb_simplex_concentrates_and_sosas_collapses():
    prob, sosas = make_lincomb_problem(num_tasks=1), lincomb_sosas(num_tasks=1)
    b, c = prob.prior, sosas.prior_belief()
    for i in range(400):  # 40 % failures, as the true human
        s2 = H_FAIL if i % 5 < 2 else 4 + H_OK
        b, c = b.update(READY, HUMAN, s2), c.update(READY, HUMAN, s2)
    assert b.mean() == pytest.approx(LINCOMB_TRUE, abs=0.03)
    assert c.probs[0] > 0.999  # the SO-SAS is sure the human is MC_1 (fails 0.1, not 0.4)


def test_lincomb_true_theta_is_validated():
    with pytest.raises(ModelError, match="1-simplex"):
        make_lincomb_problem(true_theta=(0.7, 0.7))
