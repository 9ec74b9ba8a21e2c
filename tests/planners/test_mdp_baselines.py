"""Ch.4 MDP baselines: the policies the seed describes in simple states, hand-checked MDP pieces."""

import numpy as np
import pytest

from hybridsa.domains import skill_game as sg
from hybridsa.domains.uav import ALERT, AUTO, HUMAN, TIRED, make_uav, make_uav_problem
from hybridsa.planners.baselines.mdp_baselines import (
    DeterministicHumanPolicy,
    MixedHumanMDPPolicy,
    StochasticHumanPolicy,
    deterministic_human_mdp,
    mixed_human_mdp,
    observable_profile_mdp,
)
from hybridsa.planners.baselines.policies import PolicyPlanner
from hybridsa.planners.solvers.value_iteration import value_iteration
from hybridsa.runs.episodes import run_episode


def test_deterministic_mdp_counts_human_tasks_by_hand():
    m = make_uav(n_f=3, num_waypoints=2)
    mdp = deterministic_human_mdp(m, 3)
    C = 4
    s0 = m.sosas.initial_state
    good = m.space.encode(("W1", 1, 0))
    # c = 0 (alert): human succeeds 0.9 and the count goes to 1; auto keeps c.
    assert mdp.T[s0 * C + 0, HUMAN, good * C + 1] == pytest.approx(0.9)
    assert mdp.T[s0 * C + 0, AUTO, good * C + 0] == pytest.approx(0.6)
    # c = 3 = n: tired, 0.3, the count stays capped.
    assert mdp.T[s0 * C + 3, HUMAN, good * C + 3] == pytest.approx(0.3)
    # Two waypoints, tired human, auto: V = -(20 + 60) - 20 * (expected retakes (1/0.6 - 1) * 2).
    V = value_iteration(mdp).V
    assert V[s0 * C + 3] == pytest.approx(-80 - 2 * 20 * (1 / 0.6 - 1))


def test_deterministic_policy_is_human_for_n_f_tasks_then_auto():
    m = make_uav(n_f=3)
    pol = DeterministicHumanPolicy(m)
    s0 = m.sosas.initial_state
    assert [pol.act(s0) for _ in range(5)] == [HUMAN, HUMAN, HUMAN, AUTO, AUTO]
    pol.reset()
    assert pol.act(s0) == HUMAN
    # Behind the Planner contract (check_planner needs a search: a policy runs 0 simulations).
    planner = PolicyPlanner(m, DeterministicHumanPolicy(m))
    assert [planner.plan(s0, m.prior_belief()).action for _ in range(4)] == [HUMAN] * 3 + [AUTO]
    planner.reset()  # forwarded to the policy: the task count starts again
    assert planner.plan(s0, m.prior_belief()).action == HUMAN


def test_stochastic_policy_follows_a_sampled_profile():
    m = make_uav(n_f=1)  # fatigue 0.5 per human task
    V = value_iteration(observable_profile_mdp(m))
    s0 = m.sosas.initial_state
    pol = StochasticHumanPolicy(m)
    assert pol.policy[s0, ALERT] == HUMAN and pol.policy[s0, TIRED] == AUTO
    assert V.V[s0 * 2 + ALERT] > V.V[s0 * 2 + TIRED]
    # The run of human tasks before the sampled profile turns tired is geometric(0.5),
    # whatever the photos show (environment transitions are ignored).
    rng = np.random.default_rng(0)
    runs = []
    for _ in range(4000):
        pol.reset()
        k = 0
        while pol.act(s0, None, rng) == HUMAN:
            k += 1
        runs.append(k)
    assert np.mean(runs) == pytest.approx(2.0, abs=0.08)


def test_uav_baselines_run_episodes_and_sosas_fig2_ordering_holds_on_average():
    p = make_uav_problem(5)
    det = PolicyPlanner(p.model, DeterministicHumanPolicy(p.model))
    sto = PolicyPlanner(p.model, StochasticHumanPolicy(p.model), seed=1)
    r_det = np.mean([run_episode(p, det, None, i).ret for i in range(300)])
    r_sto = np.mean([run_episode(p, sto, None, i).ret for i in range(300)])
    assert -400 < r_sto < r_det < -200


def test_mixed_human_mdp_pools_by_data_visits():
    m = sg.make_skill_game(50)
    low, high = m.sosas.operators[0].profile_models
    s0 = m.sosas.initial_state
    # Equal visits at the start (150 games each): the plain average.
    mdp = mixed_human_mdp(m, [0.5, 0.5], m.info["visit_counts"])
    np.testing.assert_allclose(mdp.T[s0, sg.HUMAN], 0.5 * low[s0] + 0.5 * high[s0])
    # A state only one player's data reach takes that player's model.
    v = np.zeros((2, m.num_states))
    v[1, :] = 1.0
    mdp = mixed_human_mdp(m, [0.5, 0.5], v)
    np.testing.assert_allclose(mdp.T[s0, sg.HUMAN], high[s0])
    with pytest.raises(ValueError, match="weights"):
        mixed_human_mdp(m, [0.7, 0.7])


def test_mixed_policy_extremes_match_known_skill_policies():
    m0, m100 = sg.make_skill_game(0), sg.make_skill_game(100)
    known = value_iteration(observable_profile_mdp(m0)).policy.reshape(m0.num_states, 2)
    s0 = m0.sosas.initial_state
    assert MixedHumanMDPPolicy(m0).act(s0) == known[s0, sg.LOW]
    assert MixedHumanMDPPolicy(m100).act(s0) == known[s0, sg.HIGH]
    assert MixedHumanMDPPolicy(m100).act(s0) == sg.HUMAN  # a skilled human takes the first shot
    assert MixedHumanMDPPolicy(m0).act(s0) == sg.AUTO  # the unskilled one does not
