"""Skill-game stand-in (seed Ch.4 section 5.2, simulated): rules, estimation by frequency, problem."""

import random

import numpy as np
import pytest

from hybridsa.domains import skill_game as sg
from hybridsa.models.momdp import Recording, frequency_model
from hybridsa.planners.search.mcts import MCTS
from hybridsa.runs.episodes import run_episode
from tests.contracts import check_planner


def test_reward_pigs_hit_plus_bonus():
    sp = sg.skill_space()
    R = sg.game_reward(sp)
    assert R[sp.encode((5, 6)), sp.encode((4, 4))] == 2
    assert R[sp.encode((2, 1)), sp.encode((1, 0))] == 11  # the last pig: +1 +10
    assert R[sp.encode((2, 3)), sp.encode((1, 3))] == 0


def test_shots_follow_the_hit_models():
    rng = random.Random(0)
    n = 20000
    # Skilled at the clear pig: hit 0.9, collapse 0.5 of those -> 6 -> 4 pigs w.p. 0.45.
    out = [len(sg.shoot("skilled", sg.SHIELDS, rng)) for _ in range(n)]
    assert np.mean(np.array(out) == 4) == pytest.approx(0.45, abs=0.015)
    assert np.mean(np.array(out) == 6) == pytest.approx(0.10, abs=0.01)
    # Unskilled: random pig, P(hit) = (2*0.6 + 2*0.2 + 2*0.1)/6 = 0.3, never two at once.
    out = [len(sg.shoot("unskilled", sg.SHIELDS, rng)) for _ in range(n)]
    assert min(out) == 5 and np.mean(np.array(out) == 5) == pytest.approx(0.3, abs=0.015)
    # Auto: a clear shot exists -> 0.85 hit.
    out = [len(sg.shoot("auto", sg.SHIELDS, rng)) for _ in range(n)]
    assert np.mean(np.array(out) < 6) == pytest.approx(0.85, abs=0.01)
    # No clear shot: auto shoots a random blocked pig ((0.3 + 0.15)/2), misses knock a layer.
    assert sg.shoot("auto", (1,), random.Random(3)) in ((), (0,), (1,))


def test_profile_estimation_by_frequency_on_a_tiny_recording():
    sp = sg.skill_space()
    s, a, b = sp.encode((5, 6)), sp.encode((4, 5)), sp.encode((4, 6))
    rec = Recording([(s, a), (s, a), (s, b), (a, sp.encode((3, 5)))], games=3)
    C = rec.counts(sp.size)
    P = frequency_model(C, sg._fallback(sp, C))
    assert P[s, a] == pytest.approx(2 / 3) and P[s, b] == pytest.approx(1 / 3)
    # An unvisited state with 6 pigs backs off to the kill frequencies seen with 6 pigs.
    u = sp.encode((2, 6))
    assert P[u, sp.encode((1, 5))] == pytest.approx(2 / 3) and P[u, sp.encode((1, 6))] == pytest.approx(1 / 3)
    np.testing.assert_allclose(P.sum(axis=1), 1.0)


def test_estimated_models_rank_the_players_and_problem_runs():
    models, visits = sg.estimated_models(150, 0)
    assert visits.shape == (3, 42) and visits[:, sg.skill_space().encode((5, 6))].tolist() == [150] * 3
    m = sg.make_skill_game(50)
    s0 = m.sosas.initial_state
    # P(no pig on the first shot): skilled < auto < unskilled (PLAYERS = unskilled, skilled, auto).
    stay = sg.skill_space().encode((4, 6))
    p_miss = [models[k][s0, stay] for k in range(3)]
    assert p_miss[1] < p_miss[2] < p_miss[0]
    p = sg.make_skill_game_problem(p_d=50)
    np.testing.assert_allclose(p.prior.probs, [0.5, 0.5])
    check_planner(MCTS(p.model, max_depth=5, exploration=8), s0, p.prior, p.model)
    res = run_episode(p, MCTS(p.model, max_depth=5, exploration=8), 200, seed=1)
    assert res.steps <= 5 and 0 <= res.ret <= 16
    pm = sg.make_skill_game_problem(p_d=20, p_m=50, world="model")
    assert pm.env is not pm.model and pm.model.info["p_m"] == 50
