import numpy as np
import pytest

from hybridsa.domains.tiger import LISTEN, ListenTwicePolicy, make_tiger, tiger_prior
from hybridsa.planners.solvers.exact import ExactPlanner, ExactSolver, ExactTooLarge, NotExplicit
from hybridsa.planners.solvers.value_iteration import finite_horizon

GAMMA = 0.95


def brute_force_tiger(b_left: float, H: int) -> float:
    """Full belief-tree enumeration of the reset Tiger, with Bayes' rule written out (no memo)."""
    if H == 0:
        return 0.0
    p_hl = 0.85 * b_left + 0.15 * (1 - b_left)
    q_listen = -1 + GAMMA * (
        p_hl * brute_force_tiger(0.85 * b_left / p_hl, H - 1)
        + (1 - p_hl) * brute_force_tiger(0.15 * b_left / (1 - p_hl), H - 1)
    )
    # Opening resets the tiger; each of the two uninformative growls (prob 1/2) leads to b = 1/2.
    cont = sum(0.5 * brute_force_tiger(0.5, H - 1) for _ in range(2))
    q_left = b_left * -100 + (1 - b_left) * 10 + GAMMA * cont
    q_right = b_left * 10 + (1 - b_left) * -100 + GAMMA * cont
    return max(q_listen, q_left, q_right)


@pytest.mark.parametrize("H", [1, 2, 3, 5, 8])
def test_tiger_matches_independent_enumeration(H):
    tiger = make_tiger("reset", discount=GAMMA)
    solver = ExactSolver(tiger, 0, tiger_prior(tiger), H)
    assert solver.value == pytest.approx(brute_force_tiger(0.5, H), abs=1e-9)


def test_tiger_hand_values_and_dedup():
    tiger = make_tiger("reset", discount=GAMMA)
    s1 = ExactSolver(tiger, 0, tiger_prior(tiger), 1)
    assert s1.value == pytest.approx(-1.0)
    s2 = ExactSolver(tiger, 0, tiger_prior(tiger), 2)
    assert s2.value == pytest.approx(-1.95)
    q = s2.q_values(0, tiger_prior(tiger), 2)
    np.testing.assert_allclose(q, [-1.95, -45.95, -45.95])
    s8 = ExactSolver(tiger, 0, tiger_prior(tiger), 8)
    # Beliefs after listening depend only on the net growl count: heavy sharing.
    assert s8.hit_rate > 0.75 and s8.num_entries < 100, (s8.hit_rate, s8.num_entries)


@pytest.mark.parametrize("variant", ["reset", "episodic"])
def test_oracle_exact_and_fixed_policy_order(variant):
    tiger = make_tiger(variant, discount=GAMMA)
    b0, H = tiger_prior(tiger), 6
    exact = ExactSolver(tiger, 0, b0, H).value
    V = finite_horizon(tiger.known_hidden_mdp(), H).V[H]
    oracle = float(b0.probs @ V[0:2])  # joint states (s=0, x) are indices 0, 1
    listen_twice = ListenTwicePolicy(tiger)
    fixed = ExactSolver(tiger, 0, b0, H, policy=lambda s, b, k: listen_twice.act(s, b)).value
    always_listen = ExactSolver(tiger, 0, b0, H, policy=lambda s, b, k: LISTEN).value
    assert always_listen == pytest.approx(-sum(GAMMA**t for t in range(H)))
    assert oracle >= exact - 1e-12 >= fixed - 1e-12
    assert exact >= always_listen - 1e-12
    assert oracle > exact + 1.0, "knowing where the tiger is must be worth a lot"


def test_size_guard_names_size_and_fitting_horizon():
    tiger = make_tiger("reset", accuracy=0.7, discount=GAMMA)
    with pytest.raises(ExactTooLarge, match=r"max_entries=20 at depth \d+ of horizon 30.*horizon \d+ fits"):
        ExactSolver(tiger, 0, tiger_prior(tiger), 30, max_entries=20)


def test_exact_planner_follows_the_solution():
    tiger = make_tiger("reset", discount=GAMMA)
    p = ExactPlanner(tiger, horizon=4)
    b = tiger_prior(tiger)
    res = p.plan(0, b)
    assert res.action == LISTEN and res.value == pytest.approx(brute_force_tiger(0.5, 4))
    p.advance(LISTEN, 0)
    b = b.update(0, LISTEN, 0, 0)
    assert p.plan(0, b).value == pytest.approx(brute_force_tiger(0.85, 3))


def test_generative_model_is_refused_naming_what_it_lacks():
    class StepOnly:  # a generative model: step() and actions, no predictive / expected_reward
        num_actions, discount = 2, 1.0

        def actions(self, s):
            return (0, 1)

    with pytest.raises(NotExplicit, match=r"StepOnly is generative \(no predictive, expected_reward\)"):
        ExactSolver(StepOnly(), 0, tiger_prior(make_tiger()), horizon=2)
