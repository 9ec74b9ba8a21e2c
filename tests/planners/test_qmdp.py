"""QMDP: value iteration on the MDP over (s, x), then the belief-weighted Q; hand-solved Tiger values, the upper bound
on the exact value, value iteration's own answer on dense models, and sparse = dense."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import scipy.sparse as sp
from omegaconf import OmegaConf

from hybridsa.beliefs.categorical import CategoricalBelief
from hybridsa.beliefs.sparse_categorical import SparseCategoricalBelief
from hybridsa.domains.tiger import LISTEN, OPEN_LEFT, OPEN_RIGHT, make_tiger, make_tiger_problem, tiger_prior
from hybridsa.models.mdp import TabularMDP
from hybridsa.models.pomdp import TabularPOMDP
from hybridsa.models.sparse_pomdp import SparsePOMDP
from hybridsa.planners.solvers.exact import ExactSolver
from hybridsa.planners.solvers.qmdp import QMDPPlanner, QMDPTooLarge, solve_qmdp
from hybridsa.planners.solvers.value_iteration import finite_horizon, value_iteration
from hybridsa.runs.build_planner import build_planner, uses_budget
from tests.io.test_cassandra_roundtrip import random_sparse_pomdp

CONF = Path(__file__).resolve().parents[2] / "conf"


def belief(p_left, model):
    return CategoricalBelief([p_left, 1.0 - p_left], model)


# ----- Tiger, solved by hand -----


def test_tiger_q_values_are_the_hand_solved_ones():
    """Knowing the door, always open the safe one: V = 10 / (1 - 0.95) = 200, so Q(listen) = -1 + 0.95 * 200 = 189,
    Q(safe door) = 10 + 190 = 200 and Q(tiger door) = -100 + 190 = 90, whatever the (uniformly reset) tiger does."""
    m = make_tiger("reset")
    Q = solve_qmdp(m).Q  # (X, A): tiger-left, tiger-right
    np.testing.assert_allclose(Q, [[189.0, 90.0, 200.0], [189.0, 200.0, 90.0]], atol=1e-6)
    q = QMDPPlanner(m).q_values(0, tiger_prior(m))
    np.testing.assert_allclose(q, [189.0, 145.0, 145.0], atol=1e-6)


@pytest.mark.parametrize("horizon", [None, 10])
def test_tiger_policy_listens_when_unsure_and_opens_away_from_the_tiger_when_confident(horizon):
    m = make_tiger("reset")
    planner = QMDPPlanner(m, horizon=horizon)
    assert planner.plan(0, tiger_prior(m)).action == LISTEN
    assert planner.plan(0, belief(0.95, m), steps_left=5).action == OPEN_RIGHT  # tiger left: open right
    assert planner.plan(0, belief(0.05, m), steps_left=5).action == OPEN_LEFT
    # the threshold of the infinite-horizon policy: open when 200 p + 90 (1 - p) > 189, i.e. p > 0.9
    if horizon is None:
        assert planner.plan(0, belief(0.89, m)).action == LISTEN
        assert planner.plan(0, belief(0.91, m)).action == OPEN_RIGHT


def test_qmdp_upper_bounds_the_exact_value_of_tiger():
    """QMDP assumes the door is seen after one step: at the same horizon its value at any belief is at least the
    Bayes-optimal one, action by action (exact solver, horizon 6)."""
    problem = make_tiger_problem(max_steps=6)
    m = problem.model
    exact = ExactSolver(m, 0, problem.prior, horizon=6)
    planner = QMDPPlanner(m, horizon=6)
    q = planner.q_values(0, problem.prior, 6)
    q_star = exact.q_values(0, problem.prior, 6)
    assert np.all(q >= q_star - 1e-9), (q, q_star)
    assert q.max() >= exact.value - 1e-9
    assert q.max() > exact.value + 1.0  # the bound is not tight here: information costs the real policy
    listened = problem.prior.update(0, LISTEN, 0, 0)  # a deeper belief too (heard left once: 0.85 / 0.15)
    np.testing.assert_array_less(exact.q_values(0, listened, 5) - 1e-9, planner.q_values(0, listened, 5))


# ----- terminal states and legal actions -----


def test_episodic_tiger_opening_ends_the_episode():
    """Opening a door enters the absorbing state: Q(open) is its reward alone, Q(listen) = -1 + 0.95 * 10 = 8.5."""
    m = make_tiger("episodic")
    v = solve_qmdp(m)
    np.testing.assert_allclose(v.Q[:2], [[8.5, -100.0, 10.0], [8.5, 10.0, -100.0]], atol=1e-9)
    assert np.all(v.Q[2:] == 0.0)  # the terminal observable state is never acted in
    planner = QMDPPlanner(m)
    assert planner.plan(0, belief(0.95, m)).action == LISTEN  # 0.95 * 10 - 0.05 * 100 = 4.5 < 8.5
    assert planner.plan(0, belief(0.995, m)).action == OPEN_RIGHT


def sparse_episodic_tiger() -> SparsePOMDP:
    """Episodic Tiger as one observable state: hidden 0 / 1 = tiger left / right, 2 = a door opened (terminal)."""
    X, A, Z = 3, 3, 3
    T = np.zeros((X, A, X))
    T[:2, LISTEN, :2] = np.eye(2)
    T[:, OPEN_LEFT:, 2] = 1.0
    T[2, LISTEN, 2] = 1.0
    O = np.zeros((A, X, Z))
    O[LISTEN, :2, :2] = [[0.85, 0.15], [0.15, 0.85]]
    O[:, 2, 2] = 1.0
    O[OPEN_LEFT:, :2, 2] = 1.0
    R = np.zeros((X, A))
    R[:2, LISTEN] = -1.0
    R[0, OPEN_LEFT] = R[1, OPEN_RIGHT] = -100.0
    R[1, OPEN_LEFT] = R[0, OPEN_RIGHT] = 10.0
    return SparsePOMDP(
        sp.csr_matrix(T.reshape(X * A, X)), R, sp.csr_matrix(O.reshape(A * X, Z)), 0.95, terminal_hidden=[0, 0, 1]
    )


def test_terminal_hidden_states_of_a_sparse_model_end_the_episode():
    """The same episodic Tiger with the end as a terminal hidden state gives the dense model's Q."""
    sparse, dense = sparse_episodic_tiger(), make_tiger("episodic")
    np.testing.assert_allclose(solve_qmdp(sparse).Q[:2], solve_qmdp(dense).Q[:2], atol=1e-9)
    np.testing.assert_allclose(solve_qmdp(sparse, 4).Q[:, :2], solve_qmdp(dense, 4).Q[:, :2], atol=1e-12)
    b = SparseCategoricalBelief.from_probs([0.995, 0.005, 0.0], sparse)
    assert QMDPPlanner(sparse).plan(0, b).action == OPEN_RIGHT


def random_momdp(seed=0, S=3, X=2, A=3):
    """A dense TabularPOMDP with an absorbing observable state 2 and action 1 illegal in state 0."""
    rng = np.random.default_rng(seed)
    T = rng.dirichlet(np.ones(S * X), size=(S, X, A)).reshape(S, X, A, S, X)
    T[2] = 0.0
    for x in range(X):
        T[2, x, :, 2, x] = 1.0
    O = rng.dirichlet(np.ones(2), size=(A, S, X))
    legal = np.ones((S, A), dtype=bool)
    legal[0, 1] = False
    return TabularPOMDP(T, rng.normal(size=(S, X, A)), O, discount=0.9, terminal=[False, False, True], legal=legal)


def test_dense_qmdp_is_value_iteration_on_the_known_hidden_mdp():
    """Legal actions and terminal states as value_iteration / finite_horizon treat them on the (s, x) MDP."""
    m = random_momdp()
    mdp: TabularMDP = m.known_hidden_mdp()
    np.testing.assert_allclose(solve_qmdp(m, epsilon=1e-12).Q, value_iteration(mdp, 1e-12).Q, atol=1e-9)
    np.testing.assert_allclose(solve_qmdp(m, 5).Q, finite_horizon(mdp, 5).Q, atol=1e-12)
    planner = QMDPPlanner(m)
    res = planner.plan(0, CategoricalBelief([0.5, 0.5], m))
    assert res.action in m.actions(0) and np.isnan(res.q_values[1]) and np.isfinite(res.q_values[[0, 2]]).all()


# ----- sparse = dense -----


@pytest.mark.parametrize("horizon", [None, 7])
def test_sparse_qmdp_equals_dense_qmdp_on_the_same_model(horizon):
    rng = np.random.default_rng(2)
    sparse = random_sparse_pomdp(rng, X=30, A=3, Z=4)
    dense = sparse.to_dense()
    vs, vd = solve_qmdp(sparse, horizon), solve_qmdp(dense, horizon)
    np.testing.assert_allclose(vs.Q, vd.Q, rtol=0, atol=1e-9)
    ps, pd = QMDPPlanner(sparse, horizon), QMDPPlanner(dense, horizon)
    for _ in range(20):
        p = rng.dirichlet(np.full(30, 0.3))
        p[p < 0.02] = 0.0
        p /= p.sum()
        qs = ps.q_values(0, SparseCategoricalBelief.from_probs(p, sparse), 3)
        for b in (CategoricalBelief(p, dense), CategoricalBelief(p, sparse)):
            np.testing.assert_allclose(pd.q_values(0, b, 3), qs, atol=1e-9)
        assert ps.plan(0, SparseCategoricalBelief.from_probs(p, sparse), steps_left=3).action == int(np.argmax(qs))


# ----- inputs it refuses -----


def test_bad_inputs_are_refused_by_name():
    m = make_tiger("reset")
    with pytest.raises(TypeError, match="QMDP needs an explicit tabular POMDP .*TabularMDP"):
        solve_qmdp(TabularMDP(np.full((2, 1, 2), 0.5), np.zeros((2, 1)), discount=0.9))
    with pytest.raises(ValueError, match="needs discount < 1"):
        solve_qmdp(make_tiger("reset", discount=1.0))
    with pytest.raises(QMDPTooLarge, match=r"1000000 x 2 states x 3 actions\) would need 46 MiB, over max_bytes"):
        solve_qmdp(m, horizon=10**6, max_bytes=2**20)

    class Particles:
        pass

    with pytest.raises(TypeError, match="categorical belief .*Particles"):
        QMDPPlanner(m).plan(0, Particles())
    with pytest.raises(ValueError, match="3 hidden states; this model has 2"):
        QMDPPlanner(m).plan(0, SparseCategoricalBelief.uniform(3))


# ----- the config -----


def test_the_qmdp_config_builds_a_budgetless_planner_with_the_problems_horizon():
    pcfg = OmegaConf.load(CONF / "planner" / "qmdp.yaml")
    assert not uses_budget(pcfg)
    from hybridsa.io import make_file_problem

    continuing = make_file_problem("bundled:tiger.pomdp", max_steps=10)  # discounted, cut off: infinite horizon
    planner = build_planner(pcfg, continuing, seed=0)
    assert planner.horizon is None and planner.plan(0, continuing.prior).action == LISTEN
    finite = make_tiger_problem(max_steps=10)
    assert finite.finite_horizon
    planner = build_planner(pcfg, finite, seed=0)
    assert planner.horizon == 10 and planner.plan(0, finite.prior, steps_left=10).action == LISTEN
