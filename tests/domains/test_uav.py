"""UAV domain (seed Ch.4 Examples 1-5): eq. 2 by hand, one-step transitions by hand, the problem."""

import numpy as np
import pytest

from hybridsa.domains.uav import ALERT, AUTO, HUMAN, TIRED, fatigue_probability, make_uav, make_uav_problem
from hybridsa.planners.search.mcts import MCTS
from hybridsa.runs.episodes import run_episode
from hybridsa.types import ModelError
from tests.contracts import check_planner


@pytest.mark.parametrize("n_f, q", [(1, 0.5), (2, 1 - 0.5**0.5), (7, 1 - 0.5 ** (1 / 7))])
def test_eq2_fatigue_probability(n_f, q):
    assert fatigue_probability(n_f) == pytest.approx(q)
    # Half of the humans are tired after n_f tasks in control.
    assert (1 - fatigue_probability(n_f)) ** n_f == pytest.approx(0.5)
    with pytest.raises(ModelError):
        fatigue_probability(0)


def test_one_step_transitions_by_hand():
    m = make_uav(n_f=1)
    sp = m.space
    assert m.num_states == 64 and m.num_hidden == 2 and m.num_actions == 2
    s0 = sp.encode(("W1", 0, 0, 0, 0))
    assert m.sosas.initial_state == s0
    good = sp.encode(("W1", 1, 0, 0, 0))
    # Alert human at W1: good photo 0.9; then tired with 1 - (1/2)^(1/1) = 0.5.
    np.testing.assert_allclose(m.T[s0, ALERT, HUMAN, good], [0.45, 0.45])
    np.testing.assert_allclose(m.T[s0, ALERT, HUMAN, s0], [0.05, 0.05])
    np.testing.assert_allclose(m.T[s0, TIRED, HUMAN, good], [0.0, 0.3])
    # Autonomy: 0.6, and the dormant human keeps its profile.
    np.testing.assert_allclose(m.T[s0, ALERT, AUTO, good], [0.6, 0.0])
    np.testing.assert_allclose(m.R[s0], -20.0)  # a photo at the current waypoint
    # With W1 photographed, the next task flies to W2 (-60) and photographs on arrival.
    arrive_good, arrive_bad = sp.encode(("W2", 1, 1, 0, 0)), sp.encode(("W2", 1, 0, 0, 0))
    np.testing.assert_allclose(m.T[good, TIRED, AUTO, arrive_good, TIRED], 0.6)
    np.testing.assert_allclose(m.T[good, TIRED, AUTO, arrive_bad, TIRED], 0.4)
    np.testing.assert_allclose(m.R[good], -60.0)
    done = sp.encode(("W4", 1, 1, 1, 1))
    assert m.terminal[done] and m.terminal.sum() == 4
    np.testing.assert_allclose(m.R[done], 0.0)


def test_problem_world_and_model_differ_for_fig3_and_small_instance():
    p = make_uav_problem(n_f_d=1, n_f_m=7)
    assert p.model.info["n_f"] == 7 and p.env.info["n_f"] == 1 and p.env is not p.model
    same = make_uav_problem(3, "same")
    assert same.env is same.model
    np.testing.assert_allclose(p.prior.probs, [1.0, 0.0])  # believes alert (Example 5)
    small = make_uav_problem(2, num_waypoints=2, max_steps=6)
    assert small.model.num_states == 8 and small.max_steps == 6
    res = run_episode(small, MCTS(small.model, max_depth=6, exploration=60), 200, seed=0)
    assert res.steps <= 6 and res.ret <= -80  # at least one photo and one leg


def test_pomcp_passes_contract_and_uses_alert_human_first():
    p = make_uav_problem(3)
    m, s0 = p.model, p.initial_state
    check_planner(MCTS(m, max_depth=40, exploration=60), s0, p.prior, m)
    res = MCTS(m, max_depth=40, exploration=60, seed=0).plan(s0, p.prior, 3000)
    assert res.action == HUMAN  # certainly alert: 0.9 beats 0.6
    # After two failed human photos at W1 the human is most likely tired: hand over.
    b = p.prior.update(s0, HUMAN, s0).update(s0, HUMAN, s0)
    assert b.probs[TIRED] > 0.5
    assert MCTS(m, max_depth=40, exploration=60, seed=0).plan(s0, b, 3000).action == AUTO


def test_cheapest_mission_costs_200():
    p = make_uav_problem(n_f_d=10**6, n_f_m=13)  # the world human is never tired in practice
    from hybridsa.planners.baselines.mdp_baselines import DeterministicHumanPolicy
    from hybridsa.planners.baselines.policies import PolicyPlanner

    planner = PolicyPlanner(p.model, DeterministicHumanPolicy(p.model))  # reset() clears its task count
    rets = [run_episode(p, planner, None, i).ret for i in range(50)]
    assert max(rets) == -200.0 and all((-r - 200) % 20 == 0 for r in rets)
