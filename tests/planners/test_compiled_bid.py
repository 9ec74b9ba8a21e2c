"""Each robot's bid search (planners/bidding.py BonusModel) on the compiled bid kernel.

* the enumerated search states reproduce BonusModel.step exactly (θ-expected reward with the
  variance bonus and the horizon value, next search state, done);
* statistical equivalence of the root Q-values, visit fractions and best action with the Python
  search (the protocol of test_compiled_equivalence.py);
* determinism, the engine tag, and the fallback of a search too large to enumerate.
"""

from __future__ import annotations

import random

import numpy as np
import pytest

from hybridsa.domains.navigation import make_navigation_problem
from hybridsa.domains.sequential_tasks import make_sequential_problem
from hybridsa.planners.search import bidding
from hybridsa.planners.search.bidding import BiddingPlanner, BiddingSettings, _search
from hybridsa.planners.search.compiled.bid import lower_bid_search
from hybridsa.planners.search.mcts import MCTSSettings
from hybridsa.types import Budget
from tests.models.test_lowered import row_probs
from tests.planners.test_compiled_equivalence import ALPHA, Z_MAX, compare

SEQ = {"alpha": 0.5, "horizon": 2, "search": MCTSSettings(max_depth=50, exploration=0.5, reuse_tree=False)}
NAV = {
    "alpha": 0.99,
    "horizon": 1,
    "rescue_value": "posterior",
    "search": MCTSSettings(max_depth=50, exploration=5.0, reuse_tree=False),
}


def seq_problem():
    return make_sequential_problem(2, 3)


def nav_problem():
    return make_navigation_problem("fixed", num_robots=2, segments=3)


def posterior(p, steps=2, seed=0):
    """The shared belief after a few human outcomes of robot 0 (so the bonus is not the prior's)."""
    rng = random.Random(seed)
    m, s, b = p.model, p.initial_state, p.prior
    for _ in range(steps):
        a = m.encode(0, [0] * m.K) if m.robots[0].human_actions(s[0]) else 0
        s2 = m.step(s, [0.7] * m.dim, a, rng)[0]
        b, s = b.update(s, a, s2), s2
    return s, b


@pytest.mark.parametrize("case", ["seq", "nav"])
def test_lowered_search_equals_bonus_model_step(case):
    p, kw = (seq_problem(), SEQ) if case == "seq" else (nav_problem(), NAV)
    s, b = posterior(p)
    planner = BiddingPlanner(p.model, BiddingSettings(**kw))
    rng = random.Random(0)
    for i, bm in enumerate(planner.bonus_models):
        bm.set_root(b)
        search = lower_bid_search(bm, s[i], None)
        L = search.lowered
        assert search.keys[0] == bm.root(s[i]) and len(search.keys) > 1
        for theta in np.random.default_rng(i).random((3, p.model.dim)):
            for j, key in enumerate(search.keys):
                for a in search.actions(j):
                    r = j * L.num_actions + a
                    if L.row_start[r] == L.row_start[r + 1]:
                        continue
                    probs = row_probs(L, r, theta)
                    ks = range(L.row_start[r], L.row_start[r + 1])
                    p_k = [probs[(int(L.out_s2[k]), 0, int(L.out_o[k]))] for k in ks]
                    want_r = sum(q * L.out_reward[k] for q, k in zip(p_k, ks)) + search.row_bonus[r]
                    v = sum(q * search.out_v[k] for q, k in zip(p_k, ks))
                    for _ in range(4):  # the horizon value depends on whether the sampled s' is final
                        st2, _, rew, done, o = bm.step(key, theta.tolist(), a, rng)
                        k = [k for k in ks if search.keys[L.out_s2[k]] == st2]
                        assert len(k) == 1 and bool(L.out_done[k[0]]) == done and o == st2
                        gate = search.row_horizon[r] and search.out_gate[k[0]]
                        assert rew == pytest.approx(want_r + (v if gate else 0.0), abs=1e-10)


def bid_stats(backend, p, kw, s, b, robot, sims, n, seed0):
    planner = BiddingPlanner(p.model, BiddingSettings(backend=backend, **kw))
    Q, V, acts = [], [], []
    for i in range(n):
        q, visits, _, _, engine = _search(
            planner, robot, s[robot], b, Budget(simulations=sims), kw["horizon"], seed0 + i
        )
        assert engine == backend
        Q.append(q)
        V.append(visits / visits.sum())
        acts.append(int(np.nanargmax(q)))
    # Rounded: a robot action's Q is often the same number in every search (expected rewards of a
    # constant row), and round-off of 1e-17 must not count as a difference in welch_z.
    return np.round(np.array(Q), 12), np.array(V), np.array(acts)


@pytest.mark.parametrize("case,robot,sims", [("seq", 1, 150), ("nav", 0, 150)])
def test_bid_search_equivalent(case, robot, sims):
    p, kw = (seq_problem(), SEQ) if case == "seq" else (nav_problem(), NAV)
    s, b = posterior(p)
    py = bid_stats("python", p, kw, s, b, robot, sims, 100, 0)
    co = bid_stats("compiled", p, kw, s, b, robot, sims, 300, 100_000)
    stats = compare(py, co, py[0].shape[1])
    assert stats["z_q"] < Z_MAX and stats["z_visits"] < Z_MAX and stats["p_action"] > ALPHA, stats


def test_checker_detects_a_different_bonus():
    """Power: the compiled search with α = 0.8 instead of 0.5 fails the check."""
    p = seq_problem()
    s, b = posterior(p)
    py = bid_stats("python", p, SEQ, s, b, 1, 150, 100, 0)
    co = bid_stats("compiled", p, {**SEQ, "alpha": 0.8}, s, b, 1, 150, 300, 100_000)
    stats = compare(py, co, py[0].shape[1])
    assert not (stats["z_q"] < Z_MAX and stats["z_visits"] < Z_MAX and stats["p_action"] > ALPHA), stats


def test_bids_deterministic_and_engine_tagged():
    p = nav_problem()
    s, b = posterior(p)
    runs = [
        BiddingPlanner(p.model, BiddingSettings(backend="compiled", **NAV), seed=4).plan(s, b, 0.01) for _ in range(2)
    ]
    assert runs[0].info["engine"] == "compiled"
    r1, r2 = (
        BiddingPlanner(p.model, BiddingSettings(backend="compiled", **NAV), seed=4).plan(s, b, 500) for _ in range(2)
    )
    assert r1.info["bids"] == r2.info["bids"] and r1.action == r2.action
    assert BiddingPlanner(p.model, BiddingSettings(backend="python", **NAV)).plan(s, b, 50).info["engine"] == "python"


def test_too_large_search_falls_back(monkeypatch):
    p = seq_problem()
    s, b = posterior(p)
    bm = BiddingPlanner(p.model, BiddingSettings(**SEQ)).bonus_models[0]
    bm.set_root(b)
    assert lower_bid_search(bm, s[0], None, max_states=3) is None
    from hybridsa.planners.search.compiled import bid

    monkeypatch.setattr(bid, "MAX_STATES", 3)
    monkeypatch.setattr(bid.lower_bid_search, "__defaults__", (None, 3))
    auto = BiddingPlanner(p.model, BiddingSettings(backend="auto", **SEQ)).plan(s, b, 50)
    assert auto.info["engine"] == "python"
    with pytest.raises(ValueError, match="too large to enumerate"):
        BiddingPlanner(p.model, BiddingSettings(backend="compiled", **SEQ)).plan(s, b, 50)
    with pytest.raises(ValueError, match="backend must be"):
        BiddingSettings(backend="gpu")
    assert bidding.BiddingSettings().backend == "auto"
