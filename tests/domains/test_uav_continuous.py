"""UAV with continuous tiredness (seed Ch.6 §6.2): costs, tiredness drift, factories, planner sanity."""

import math
import random
from dataclasses import replace

import numpy as np
import pytest

from hybridsa.domains.uav import AUTO, HUMAN
from hybridsa.domains.uav_continuous import (
    ba_momdp_belief,
    cont_momdp_belief,
    cont_momdp_model,
    make_uav_ba_momdp,
    make_uav_continuous,
    make_uav_continuous_problem,
)
from hybridsa.planners.make import mcts
from hybridsa.planners.search.mcts import MCTSSettings
from hybridsa.runs.episodes import run_episode


def cont_momdp_planner(p, seed, st, n_m="same"):
    return mcts(p, seed, st, model=lambda problem: cont_momdp_model(problem, n_m))


def ba_momdp_planner(p, seed, st):
    return mcts(p, seed, st, model=make_uav_ba_momdp)


def test_problem_world_and_model():
    p = make_uav_continuous_problem(n_t=3, n_m=7)
    assert p.env.info["n"] == 3.0 and p.model.info["n"] == 7.0 and p.info["n_t"] == 3.0
    assert p.sample_hidden(np.random.default_rng(0)) == [1.0, 0.0]  # b_0(0) = 1: known alert
    np.testing.assert_allclose(p.env.drift_mean[0, HUMAN], [-1 / 3, 1 / 3])
    sp = p.model.space
    s0, good = p.initial_state, sp.encode(("W1", 1, 0, 0, 0))
    # P(good photo) = 0.9 - 0.6 s_h; the autonomy's is 0.6
    lik = p.model.likelihood(s0, HUMAN, good, good, np.array([[1, 0], [0.5, 0.5], [0, 1.0]]))
    np.testing.assert_allclose(lik, [0.9, 0.6, 0.3])
    assert p.model.transition_prob(s0, [0.5, 0.5], AUTO, good) == pytest.approx(0.6)
    assert make_uav_continuous_problem(n_t=4).model is make_uav_continuous(4.0)  # cached, shared


def test_autonomy_only_mission_costs_60_per_attempt():
    """Four good photos at 0.6 each: 4/0.6 attempts at 60 on average = 400."""
    m = make_uav_continuous(5.0)
    rng, n, costs = random.Random(0), 4000, []
    for _ in range(n):
        s, ret, done = m.initial_state, 0.0, False
        while not done:
            s, _, r, done, _ = m.step(s, [1.0, 0.0], AUTO, rng)
            ret += r
        costs.append(-ret)
    sd = 60 * math.sqrt(4 * 0.4 / 0.36)  # variance of a sum of 4 geometrics
    assert np.mean(costs) == pytest.approx(400.0, abs=4 * sd / math.sqrt(n))


def test_tiredness_grows_by_one_over_n_per_human_task():
    m = make_uav_continuous(4.0, sigma=0.05)
    rng, n = random.Random(1), 5000
    after2 = []
    for _ in range(n):
        s, x = m.initial_state, [1.0, 0.0]
        for _ in range(2):
            s, x, *_ = m.step(s, x, HUMAN, rng)
        after2.append(x[1])
    # 0 -> N(1/4, σ²) (clipped at 0: 5 σ away, negligible) -> + N(1/4, σ²): mean 0.5, var 2σ²
    assert np.mean(after2) == pytest.approx(0.5, abs=4 * 0.05 * math.sqrt(2 / n))
    assert np.var(after2) == pytest.approx(2 * 0.05**2, rel=0.1)


def test_factories_use_n_m_for_search_and_belief():
    p = make_uav_continuous_problem(n_t=9)
    st = MCTSSettings(max_depth=40, exploration=300.0, seed=0)
    assert cont_momdp_planner(p, 0, st, n_m=2).model.info["n"] == 2.0
    assert cont_momdp_planner(p, 0, st).model.info["n"] == 9.0
    b = cont_momdp_belief(p, seed=3, n_m=2)
    s0 = p.initial_state
    post = b.update(s0, HUMAN, p.model.space.encode(("W1", 1, 0, 0, 0)))
    # all particles start at s_h = 0, so the update moves them by N(1/2, 0.1²)
    assert post.mean()[1] == pytest.approx(0.5, abs=4 * 0.1 / math.sqrt(200))
    ba = ba_momdp_belief(p, seed=0)
    np.testing.assert_allclose(ba.marginal(), [1, 0, 0, 0])


def test_cont_momdp_retires_a_human_it_believes_tired():
    """n_m = 2: after two human tasks s_h ≈ 1 (good photo 0.3 < 0.6) -> the autonomy;
    n_m = 9 at the alert start (0.9 > 0.6 for several tasks) -> the human."""
    p = make_uav_continuous_problem(n_t=5)
    st = MCTSSettings(max_depth=40, exploration=300.0, seed=0)
    s0, sp = p.initial_state, p.model.space
    b = cont_momdp_belief(p, seed=1, n_m=2)
    b = b.update(s0, HUMAN, s0).update(s0, HUMAN, s0)
    assert b.mean()[1] > 0.9
    assert cont_momdp_planner(p, 0, st, n_m=2).plan(s0, b, 3000).action == AUTO
    fresh = cont_momdp_belief(p, seed=1, n_m=9)
    assert cont_momdp_planner(p, 0, st, n_m=9).plan(s0, fresh, 3000).action == HUMAN
    assert sp.decode(s0) == ("W1", 0, 0, 0, 0)


def test_episodes_finish_with_both_planners():
    p = make_uav_continuous_problem(n_t=3)
    st = MCTSSettings(max_depth=40, exploration=300.0, seed=0)
    for planner, belief in [
        (cont_momdp_planner(p, 0, st), cont_momdp_belief(p, seed=2)),
        (ba_momdp_planner(p, 0, st), ba_momdp_belief(p)),
    ]:
        res = run_episode(replace(p, prior=belief), planner, 100, seed=5)
        assert not res.failed and res.ret == -60.0 * res.steps and res.steps >= 4
