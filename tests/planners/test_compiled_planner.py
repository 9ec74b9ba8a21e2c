"""CompiledMCTS: the Planner contract, exact small cases, determinism, node cap, growth, reuse."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from hybridsa.beliefs.categorical import CategoricalBelief
from hybridsa.domains.tiger import LISTEN, make_tiger, tiger_prior
from hybridsa.models.mdp import TabularMDP
from hybridsa.planners.search.compiled import CompiledMCTS, can_compile
from hybridsa.planners.search.evaluators import PolicyRollout, RandomRollout, UniformPrior, ValueFunction
from hybridsa.planners.search.goal_distance import GoalDistance
from hybridsa.planners.search.mcts import MCTS
from hybridsa.types import Budget
from tests.contracts import check_planner

POINT = CategoricalBelief([1.0])
ROOT = Path(__file__).resolve().parents[2]


def bandit():
    # One decision then a terminal state; rewards 1, 2, 0.5.
    T = np.zeros((2, 3, 2))
    T[:, :, 1] = 1.0
    return TabularMDP(T, [[1.0, 2.0, 0.5], [0.0, 0.0, 0.0]], discount=1.0, terminal=[1])


def chain(S=400, A=2, seed=0):
    """A random sparse MDP with many states, so nearly every simulation expands a new node."""
    rng = np.random.default_rng(seed)
    T = np.zeros((S, A, S))
    for s in range(S):
        for a in range(A):
            T[s, a, rng.choice(S, 3, replace=False)] = rng.dirichlet(np.ones(3))
    return TabularMDP(T, rng.normal(size=(S, A)), discount=0.95)


def same(r1, r2):
    np.testing.assert_array_equal(r1.q_values, r2.q_values)
    np.testing.assert_array_equal(r1.visits, r2.visits)
    assert r1.action == r2.action and r1.simulations == r2.simulations
    assert r1.info["tree_nodes"] == r2.info["tree_nodes"]


def test_contract_and_engine_tag():
    res = check_planner(CompiledMCTS(bandit(), max_depth=3), 0, POINT, bandit())
    tiger = make_tiger()
    res = check_planner(CompiledMCTS(tiger, max_depth=5, exploration=20), 0, tiger_prior(tiger), tiger)
    assert res.info["engine"] == "compiled"


def test_bandit_q_values_exact():
    res = CompiledMCTS(bandit(), max_depth=3, exploration=1.0).plan(0, POINT, 300)
    np.testing.assert_allclose(res.q_values, [1.0, 2.0, 0.5], rtol=0, atol=1e-12)
    assert res.action == 1 and res.visits.sum() == 300 and res.simulations == 300


def test_tiger_horizon_one_by_hand():
    tiger = make_tiger("reset", discount=0.95)
    r1 = CompiledMCTS(tiger, max_depth=1, exploration=400, seed=1).plan(0, tiger_prior(tiger), 20000)
    assert r1.action == LISTEN
    assert r1.q_values[LISTEN] == pytest.approx(-1.0, abs=1e-12)
    assert r1.q_values[1] == pytest.approx(-45.0, abs=11.0)  # 0.5*10 + 0.5*(-100), SE < 2.75


def test_same_seed_same_result_and_seeds_differ():
    tiger = make_tiger()
    b = tiger_prior(tiger)
    runs = [CompiledMCTS(tiger, max_depth=10, exploration=20, seed=s).plan(0, b, 3000) for s in (7, 7, 8)]
    same(runs[0], runs[1])
    assert not np.array_equal(runs[0].q_values, runs[2].q_values)


def test_interleaved_planners_stay_deterministic():
    # numba's generator is process-global: each plan call reseeds it, so interleaving is harmless.
    tiger = make_tiger()
    b = tiger_prior(tiger)
    solo = CompiledMCTS(tiger, max_depth=8, exploration=20, seed=3)
    r_solo = [solo.plan(0, b, 500) for _ in range(2)]
    p, other = CompiledMCTS(tiger, max_depth=8, exploration=20, seed=3), CompiledMCTS(tiger, seed=4)
    r = []
    for _ in range(2):
        r.append(p.plan(0, b, 500))
        other.plan(0, b, 300)
    same(r_solo[0], r[0])
    same(r_solo[1], r[1])


SCRIPT = """
import numpy as np
from hybridsa.domains.tiger import make_tiger, tiger_prior
from hybridsa.planners.search.compiled import CompiledMCTS
m = make_tiger()
r = CompiledMCTS(m, max_depth=10, exploration=20, seed=11).plan(0, tiger_prior(m), 2000)
print(repr(r.q_values.tolist()), r.visits.tolist(), r.info["tree_nodes"])
"""


def test_same_seed_same_result_across_processes():
    env = {"PYTHONPATH": str(ROOT), "PATH": "/usr/bin:/bin"}
    out = subprocess.run(
        [sys.executable, "-c", SCRIPT], capture_output=True, text=True, env=env, check=True, cwd=ROOT
    ).stdout
    m = make_tiger()
    r = CompiledMCTS(m, max_depth=10, exploration=20, seed=11).plan(0, tiger_prior(m), 2000)
    assert out == f"{r.q_values.tolist()!r} {r.visits.tolist()} {r.info['tree_nodes']}\n"


def test_growth_past_capacity_changes_nothing():
    m = chain()
    small = CompiledMCTS(m, max_depth=30, exploration=2.0, seed=5, capacity=8)
    big = CompiledMCTS(m, max_depth=30, exploration=2.0, seed=5, capacity=1 << 14)
    r_small, r_big = small.plan(0, POINT, 3000), big.plan(0, POINT, 3000)
    assert small.tree.capacity >= r_small.info["tree_nodes"] > 1000  # grew from 8 by doubling
    same(r_small, r_big)


def test_node_cap_matches_python_engine():
    m = chain()
    for cap in (1, 50):
        co = CompiledMCTS(m, max_depth=30, exploration=2.0, max_nodes=cap, seed=0)
        py = MCTS(m, max_depth=30, exploration=2.0, max_nodes=cap, seed=0)
        rc, rp = co.plan(0, POINT, 2000), py.plan(0, POINT, 2000)
        # Past the cap every simulation still runs and evaluates at the frontier.
        assert rc.simulations == rp.simulations == 2000 and rc.visits.sum() == 2000
        assert rc.info["tree_nodes"] == rp.info["tree_nodes"] == cap


def test_tree_reuse_after_advance():
    tiger = make_tiger()
    b = tiger_prior(tiger)
    p = CompiledMCTS(tiger, max_depth=8, exploration=20, seed=2)
    p.plan(0, b, 4000)
    child = p.tree.child(0, LISTEN, 0)  # tiger's legal slot j is action j
    n_child, q_child = p.tree.edge_n[child].copy(), p.tree.edge_q[child].copy()
    p.advance(LISTEN, 0)
    assert p.num_nodes > 1
    np.testing.assert_array_equal(p.tree.edge_n[0], n_child)
    np.testing.assert_array_equal(p.tree.edge_q[0], q_child)
    # The kept subtree is closed: every child id lies inside it.
    heads = p.tree.child_head[: p.num_nodes]
    assert heads.max() < p.num_nodes and p.tree.node_next[: p.num_nodes].max() < p.num_nodes
    res = p.plan(0, b.update(0, LISTEN, 0, 0), 1000)
    assert res.visits.sum() == n_child.sum() + 1000  # the search continued on the kept subtree
    # An unseen step (door-opened cannot follow listen) drops the tree.
    p.advance(LISTEN, 2)
    assert p.num_nodes == 0


@pytest.mark.parametrize("make", [make_tiger, lambda: chain(S=60)])  # a dense and a sparse child table
def test_a_cleared_tree_is_a_fresh_one(make):
    """clear() resets only the nodes in use (the kernel never writes past the count): every array must then equal
    a newly allocated tree's, and a search on it must equal a new planner's, after a search that grew the tree."""
    from hybridsa.planners.search.compiled.tree import _FIELDS, CompiledTree

    m = make()
    b = tiger_prior(m) if isinstance(m, type(make_tiger())) else POINT
    used = CompiledMCTS(m, max_depth=12, exploration=5.0, seed=4, capacity=64)
    used.plan(0, b, 3000)
    assert used.tree.capacity > 64 and used.num_nodes > 64  # it grew
    used.tree.clear()
    fresh = CompiledTree(used.tree.num_actions, used.tree.num_observations, used.tree.capacity)
    for f in _FIELDS:
        np.testing.assert_array_equal(getattr(used.tree, f), getattr(fresh, f), err_msg=f)
    assert used.tree.num_nodes == 0
    used.reset()
    new = CompiledMCTS(m, max_depth=12, exploration=5.0, seed=4)
    new.np_rng.bit_generator.state = used.np_rng.bit_generator.state  # the same stream from here on
    again, fresh_res = used.plan(0, b, 500), new.plan(0, b, 500)
    assert again.visits.sum() == 500 and again.info["tree_nodes"] == fresh_res.info["tree_nodes"]
    np.testing.assert_array_equal(again.visits, fresh_res.visits)
    np.testing.assert_array_equal(again.q_values, fresh_res.q_values)


def test_root_summary_is_numpys_argmax_and_nanmax():
    """root_summary (one compiled call) gives what the numpy it replaced gives: visits and Q by action id (0 / NaN
    where illegal or unvisited), the first of tied maxima, legal[0] and NaN when nothing was visited."""
    from hybridsa.planners.search.compiled.tree import root_summary

    rng = np.random.default_rng(0)
    for trial in range(300):
        A = int(rng.integers(1, 6))
        k = int(rng.integers(1, A + 1))
        legal = np.full(A, -1, dtype=np.int64)
        legal[:k] = rng.permutation(A)[:k]
        edge_n = rng.integers(0, 3, size=A) * (trial % 7 != 0)  # every 7th: nothing visited
        edge_q = rng.integers(-2, 2, size=A).astype(float)  # ties
        for by_visits in (False, True):
            got = root_summary(edge_n, edge_q, legal, k, A, by_visits)
            q, visits = np.full(A, np.nan), np.zeros(A, dtype=np.int64)
            acts = legal[:k]
            visits[acts] = edge_n[:k]
            seen = edge_n[:k] > 0
            q[acts[seen]] = edge_q[:k][seen]
            if not seen.any():
                want = (acts[0], np.nan)
            else:
                want = (np.argmax(visits) if by_visits else np.nanargmax(q), np.nanmax(q))
            assert got[0] == want[0] and (got[1] == want[1] or np.isnan(got[1]) and np.isnan(want[1])), (trial, got)
            np.testing.assert_array_equal(got[2], q)
            np.testing.assert_array_equal(got[3], visits)


def test_no_reuse_setting_rebuilds_each_call():
    tiger = make_tiger()
    p = CompiledMCTS(tiger, max_depth=5, exploration=20, reuse_tree=False)
    p.plan(0, tiger_prior(tiger), 500)
    p.advance(LISTEN, 0)
    assert p.plan(0, tiger_prior(tiger), 300).visits.sum() == 300


def test_time_budget_overshoot_is_small():
    tiger = make_tiger()
    p = CompiledMCTS(tiger, max_depth=10, exploration=20)
    p.plan(0, tiger_prior(tiger), 100)  # load the kernel first
    p.reset()
    res = p.plan(0, tiger_prior(tiger), Budget(seconds=0.05))
    assert res.simulations > 100 and res.seconds < 0.05 + 0.03


def test_can_compile_and_clear_refusals():
    tiger = make_tiger()
    assert can_compile(tiger) and can_compile(tiger, RandomRollout(), UniformPrior())
    assert not can_compile(tiger, PolicyRollout(lambda s, x, rng: 0))
    assert not can_compile(tiger, ValueFunction(lambda s, x, d: 0.0))
    assert not can_compile(tiger, GoalDistance())  # no support graph for a POMDP
    assert not can_compile(object())
    with pytest.raises(TypeError, match="has no lower"):
        CompiledMCTS(object())
    with pytest.raises(TypeError, match="no compiled twin"):
        CompiledMCTS(tiger, evaluator=PolicyRollout(lambda s, x, rng: 0))
    with pytest.raises(ValueError, match="outside"):
        CompiledMCTS(tiger).plan(5, tiger_prior(tiger), 10)
    with pytest.raises(ValueError, match=r"ints in \[0, 2\)"):
        CompiledMCTS(tiger).plan(0, CategoricalBelief([0.0, 0.0, 1.0]), 10)
    with pytest.raises(ValueError, match="max_nodes"):
        CompiledMCTS(tiger, max_nodes=0)


def test_hppmdp_belief_of_the_wrong_dimension_is_refused():
    from hybridsa.domains.grid5 import make_grid5_problem

    p = make_grid5_problem()
    planner = CompiledMCTS(p.model, max_depth=10, evaluator=GoalDistance())
    with pytest.raises(ValueError, match="θ samples must have shape"):
        planner.plan(p.initial_state, tiger_prior(make_tiger()), 10)
