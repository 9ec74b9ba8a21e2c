"""Statistical equivalence of the compiled and the Python MCTS back ends, per model family.

The two engines draw different random numbers, so their results agree in distribution only.
For each configuration, ``N_PY`` seeded Python searches and ``N_CO`` compiled ones (the
compiled engine is cheap, so it takes more; the tests allow unequal counts) give per action:

* the root Q-value (over the searches that visited the action) and the root visit fraction:
  each compared by a Welch z-statistic, |z| < Z_MAX;
* the chosen action: a chi-square test of homogeneity of the two engines' counts, p > ALPHA.

Z_MAX = 4.0 is a two-sided level of 6e-5 per comparison, so about a hundred comparisons have
a false-alarm chance under 1%; every search is seeded, so a passing test passes every time.
``test_checker_detects_a_different_model`` shows the check has power: a Tiger whose hearing
accuracy differs by 0.1 fails it.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.stats import chi2_contingency

from hybridsa.domains.tiger import make_tiger, tiger_prior
from hybridsa.models.mdp import TabularMDP
from hybridsa.planners.search.compiled import CompiledMCTS
from hybridsa.planners.search.evaluators import RandomRollout, UniformPrior, ValueTable
from hybridsa.planners.search.goal_distance import GoalDistance
from hybridsa.planners.search.mcts import MCTS, MCTSSettings
from hybridsa.planners.search.policy_table import PolicyTableRollout
from hybridsa.planners.solvers.value_iteration import value_iteration

Z_MAX = 4.0
ALPHA = 1e-3
N_PY, N_CO = 100, 300


def run_engine(engine, model, s0, belief, sims, settings: dict, evaluator=None, prior=None, seed0=0, n=N_PY):
    """``n`` searches with seeds ``seed0 ..``; returns (Q (n, A), visit fractions (n, A), actions (n,))."""
    Q, V, acts = [], [], []
    for i in range(n):
        ev = evaluator() if evaluator is not None else None
        planner = engine(
            model, MCTSSettings(seed=seed0 + i, **settings), evaluator=ev, prior=prior() if prior is not None else None
        )
        res = planner.plan(s0, belief, sims)
        Q.append(res.q_values)
        V.append(res.visits / res.visits.sum())
        acts.append(res.action)
    return np.array(Q), np.array(V), np.array(acts)


def welch_z(a: np.ndarray, b: np.ndarray) -> float:
    a, b = a[np.isfinite(a)], b[np.isfinite(b)]
    if len(a) < 2 or len(b) < 2:
        return 0.0  # an action (almost) never visited by one engine: the visit test covers it
    se = np.sqrt(a.var(ddof=1) / len(a) + b.var(ddof=1) / len(b))
    diff = a.mean() - b.mean()
    if se == 0.0:
        return 0.0 if abs(diff) < 1e-12 else np.inf
    return float(diff / se)


def compare(py, co, num_actions) -> dict:
    """The largest |z| over Q and visit fractions, and the chi-square p of the chosen actions."""
    (q1, v1, a1), (q2, v2, a2) = py, co
    zq = max(abs(welch_z(q1[:, a], q2[:, a])) for a in range(num_actions))
    zv = max(abs(welch_z(v1[:, a], v2[:, a])) for a in range(num_actions))
    counts = np.array([np.bincount(a1, minlength=num_actions), np.bincount(a2, minlength=num_actions)])
    counts = counts[:, counts.sum(axis=0) > 0]
    p = 1.0 if counts.shape[1] < 2 else float(chi2_contingency(counts)[1])
    return {"z_q": zq, "z_visits": zv, "p_action": p}


def assert_equivalent(model, s0, belief, sims, settings, evaluator=None, prior=None, compiled_model=None):
    py = run_engine(MCTS, model, s0, belief, sims, settings, evaluator, prior, seed0=0)
    co = run_engine(
        CompiledMCTS, compiled_model or model, s0, belief, sims, settings, evaluator, prior, seed0=100_000, n=N_CO
    )
    stats = compare(py, co, model.num_actions)
    assert stats["z_q"] < Z_MAX and stats["z_visits"] < Z_MAX and stats["p_action"] > ALPHA, (
        f"engines disagree: {stats}; mean Q python {np.nanmean(py[0], 0)} compiled {np.nanmean(co[0], 0)}"
    )
    return stats


def random_mdp(seed, S=6, A=3, discount=0.9):
    rng = np.random.default_rng(seed)
    T = rng.dirichlet(np.ones(S) * 0.5, size=(S, A))
    R = rng.normal(size=(S, A))
    return TabularMDP(T, R, discount=discount)


def point():
    """The belief of an MDP (its hidden part is ignored)."""
    from hybridsa.beliefs.categorical import CategoricalBelief

    return CategoricalBelief([1.0])


@pytest.mark.parametrize(
    "settings",
    [
        {"max_depth": 3, "exploration": 100.0},  # wide exploration: Q-values with a small spread (power)
        {"max_depth": 6, "exploration": 20.0},  # focused search: the chosen action varies between seeds
    ],
)
def test_tiger_pomdp_with_observation_model(settings):
    m = make_tiger("reset")
    assert_equivalent(m, 0, tiger_prior(m), 300, settings)


def test_episodic_tiger_terminal_states():
    m = make_tiger("episodic")
    assert_equivalent(m, 0, tiger_prior(m), 300, {"max_depth": 6, "exploration": 20.0})


def test_checker_detects_a_different_model():
    m = make_tiger("reset")
    other = make_tiger("reset", accuracy=0.75)
    with pytest.raises(AssertionError, match="engines disagree"):
        assert_equivalent(m, 0, tiger_prior(m), 300, {"max_depth": 3, "exploration": 100.0}, compiled_model=other)


def test_skill_game_sosas():
    from hybridsa.domains.skill_game import make_skill_game_problem

    p = make_skill_game_problem()
    assert_equivalent(p.model, p.initial_state, p.prior, 200, {"max_depth": 5, "exploration": 8.0})


def test_uav_sosas():
    from hybridsa.domains.uav import make_uav_problem

    p = make_uav_problem()
    assert_equivalent(p.model, p.initial_state, p.prior, 150, {"max_depth": 40, "exploration": 60.0})


def test_mdp_puct_uniform_prior():
    m = random_mdp(3)
    assert_equivalent(m, 0, point(), 200, {"max_depth": 8, "exploration": 2.0, "selection": "puct"}, prior=UniformPrior)


def test_mdp_value_table_leaf():
    m = random_mdp(4)
    V = value_iteration(m).V
    assert_equivalent(m, 0, point(), 200, {"max_depth": 4, "exploration": 1.0}, evaluator=lambda: ValueTable(V))


def test_mdp_policy_table_rollout():
    m = random_mdp(5)
    table = np.random.default_rng(0).integers(0, m.num_actions, m.num_states)
    assert_equivalent(
        m, 0, point(), 200, {"max_depth": 8, "exploration": 1.0}, evaluator=lambda: PolicyTableRollout(table)
    )


def test_tiger_policy_table_by_hidden_state():
    m = make_tiger("reset")
    table = np.array([[1, 2]])  # a clairvoyant rollout: open the door without the tiger
    assert_equivalent(
        m, 0, tiger_prior(m), 300, {"max_depth": 6, "exploration": 20.0}, evaluator=lambda: PolicyTableRollout(table)
    )


def test_grid5_hppmdp_goal_distance():
    from hybridsa.domains.grid5 import make_grid5_problem

    p = make_grid5_problem()
    assert_equivalent(
        p.model, p.initial_state, p.prior, 200, {"max_depth": 40, "exploration": 5.0}, evaluator=GoalDistance
    )


def test_skill_chain_hppmdp_random_rollout():
    from hybridsa.domains.skill_chain import make_skill_chain_problem

    p = make_skill_chain_problem()
    assert_equivalent(
        p.model, p.initial_state, p.prior, 150, {"max_depth": 30, "exploration": 5.0}, evaluator=RandomRollout
    )


def test_uav_ba_momdp_root_sampled_dynamics():
    from hybridsa.domains.uav_continuous import make_uav_ba_momdp, make_uav_continuous_problem

    p = make_uav_continuous_problem()
    m = make_uav_ba_momdp(p)
    assert_equivalent(m, p.initial_state, m.belief(), 150, {"max_depth": 40, "exploration": 300.0})


def test_read_only_leaf_tables_lower_and_stay_unwritten():
    """A memoised read-only table (the θ-free value leaf) once failed to type in the kernel's first decision
    (numba's 'Cannot modify readonly array' at the lazy net path); the lowering copies it, and the memo's array is
    never written."""
    m = random_mdp(4)
    V = value_iteration(m).V.copy()
    table = np.random.default_rng(0).integers(0, m.num_actions, m.num_states)
    for arr in (V, table):
        arr.setflags(write=False)
    for ev in (ValueTable(V), PolicyTableRollout(table)):
        res = CompiledMCTS(m, MCTSSettings(max_depth=4, seed=1), evaluator=ev).plan(0, point(), 50)
        assert res.simulations == 50 and res.info["engine"] == "compiled"
    assert not V.flags.writeable and not table.flags.writeable
