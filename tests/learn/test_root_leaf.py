"""The frozen-belief network leaf (hybridsa/learn/root_leaf.py) on a Bernstein-belief HP²-MDP.

* the compiled table equals the Python evaluator, entry by entry (1e-9), and is rebuilt per search;
* before any search the table is NaN (a misuse cannot look plausible);
* the kernel reads column ``depth_left``: a depth-2 search (every leaf has 1 step left) equals a
  ``ValueTable`` search on that column, bit for bit, and a table shifted in another column changes
  a deeper search only;
* Python and compiled searches agree in distribution, and a shifted value head fails that check;
* the factory compiles it for beliefs the per-node guide cannot, refuses rollouts, and the joint
  model's ids are decoded back to its tuples.
"""

from __future__ import annotations

import numpy as np
import pytest

from hybridsa.domains.grid5 import make_grid5_problem
from hybridsa.learn.guided import guided_mcts
from hybridsa.learn.root_leaf import RootNetValue, reachable_layers
from hybridsa.planners.search.compiled.planner import CompiledMCTS, lowered_of
from hybridsa.planners.search.evaluators import ValueTable
from hybridsa.planners.search.mcts import MCTS, MCTSSettings
from tests.learn.test_compiled_guided import make_guide
from tests.planners.test_compiled_equivalence import ALPHA, Z_MAX, compare

GRID = make_grid5_problem(max_steps=8)
SET = {"max_depth": 6, "exploration": 5.0, "selection": "puct", "final": "visits"}


def _guide(**kw):
    return make_guide(GRID, max_togo=6, value_scale=3.0, value_loc=-4.0, **kw)


def test_table_equals_python_evaluator_and_follows_the_root():
    ev = RootNetValue(_guide())
    ev.bind(GRID.model, 1.0, np.random.default_rng(0))
    L = lowered_of(GRID.model)
    assert np.isnan(ev.compiled_values(L)).all() and ev.compiled_values(L).shape == (L.num_states, 1)
    rng = np.random.default_rng(0)
    tables = []
    for b in (GRID.prior, GRID.prior.update(0, 1, 1, 1)):
        ev.start_search(GRID.initial_state, b, 6)
        T = ev.compiled_values(L)
        assert T.shape == (L.num_states, 7) and (T[:, 0] == 0).all()
        layers = reachable_layers(L, GRID.initial_state, 6)
        for d in range(1, 6):  # what a depth-6 search can read: the states d steps away, with 6 - d left
            assert len(layers[d]) and np.isfinite(T[layers[d], 6 - d]).all()
        for s, k in zip(*np.nonzero(np.isfinite(T[:, 1:]))):
            assert abs(T[s, k + 1] - ev.evaluate(int(s), None, int(k + 1), rng)) < 1e-9
        tables.append(T.copy())  # copy: the evaluator reuses its table buffer at the next search
    assert np.nanmax(np.abs(tables[0] - tables[1])) > 1e-6  # the posterior moved the table


def test_a_reused_table_equals_a_fresh_one_after_searches_from_other_roots():
    """The value and prior buffers are reused across searches: what the last search wrote is reset (NaN / 0),
    so a table after searches from other roots and depths equals one built by a fresh evaluator."""
    g = _guide()
    L = lowered_of(GRID.model)
    used = RootNetValue(g, prior=True)
    used.bind(GRID.model, 1.0, np.random.default_rng(0))
    roots = [(GRID.initial_state, 6), (7, 6), (12, 4), (3, 6)]
    for s, depth in roots:
        used.start_search(s, GRID.prior, depth)
        V, P = used.compiled_values(L), used.compiled_prior(L)
        fresh = RootNetValue(g, prior=True)
        fresh.bind(GRID.model, 1.0, np.random.default_rng(0))
        fresh.start_search(s, GRID.prior, depth)
        np.testing.assert_array_equal(V, fresh.compiled_values(L))  # NaN where unread, in the same places
        np.testing.assert_array_equal(P, fresh.compiled_prior(L))


class _Eager(RootNetValue):
    """The frozen-belief leaf with its lazy table replaced: the kernel gets the eager table at every search."""

    lower_search = RootNetValue.lower_eager


def test_the_lazy_table_computes_only_what_searches_read_and_equals_the_eager_one():
    """The kernel fills the lazy table as it reads it (NET_TOGO): searches equal the eager table's bit for bit,
    every entry computed equals the eager one, far fewer are computed, and the next search starts afresh (the
    second root's searches would differ from the eager ones if entries of the first survived)."""
    from hybridsa.planners.search.evaluators import UniformPrior

    g = _guide()
    L = lowered_of(GRID.model)
    for prior in (False, True):
        lazy, eager = RootNetValue(g, prior=prior, prior_mix=0.1), _Eager(g, prior=prior, prior_mix=0.1)
        planners = [
            CompiledMCTS(GRID.model, MCTSSettings(seed=5, **SET), evaluator=ev, prior=UniformPrior())
            for ev in (lazy, eager)
        ]
        for s, b in [(GRID.initial_state, GRID.prior), (7, GRID.prior.update(0, 1, 1, 1))]:
            a, e = (p.plan(s, b, 300) for p in planners)
            np.testing.assert_array_equal(a.visits, e.visits)  # the same tree: entries agree to rounding
            np.testing.assert_allclose(a.q_values, e.q_values, rtol=0, atol=1e-12)
        lazy.start_search(7, GRID.prior, 6)
        eager.start_search(7, GRID.prior, 6)
        E = eager.compiled_values(L)
        planners[0].plan(7, GRID.prior, 50)
        T = _LAZY_TABLE(lazy, L)
        done = np.isfinite(T.values[:, 1:])
        assert 0 < done.sum() < np.isfinite(E[:, 1:]).sum() / 2, (done.sum(), np.isfinite(E[:, 1:]).sum())
        assert T.nw[0] == done.sum()  # each entry computed once
        np.testing.assert_allclose(T.values[:, 1:7][done[:, :6]], E[:, 1:][done[:, :6]], rtol=0, atol=1e-9)
        if prior:
            P = eager.compiled_prior(L)
            rows = np.nonzero(done[:, :6])
            np.testing.assert_allclose(T.prior[rows[0], rows[1] + 1], P[rows[0], rows[1] + 1], rtol=0, atol=1e-9)


def test_lazy_table_begin_resets_and_sets_the_belief_part():
    """LazyNetTable.begin(f): the computed entries are forgotten (value NaN, prior 0) and hb = b1 + f @ WB; a
    feature vector of another width is refused by name."""
    from hybridsa.planners.search.compiled.net import LazyNetTable, LoweredNet

    rng = np.random.default_rng(3)
    H, B, S, K, A = 5, 4, 6, 3, 2
    net = LoweredNet.from_layers(
        [rng.normal(size=(9, H))],
        [rng.normal(size=H)],
        rng.normal(size=(H, 1 + A)),
        rng.normal(size=1 + A),
        True,
        0.0,
        1.0,
    )
    WB = rng.normal(size=(B, H))
    t = LazyNetTable(net, rng.normal(size=(S, H)), rng.normal(size=(K, H)), np.zeros(H), A, True, 0.0, WB=WB)
    t.values[2, 1], t.prior[2, 1] = 7.0, 0.5
    t.written[0], t.nw[0] = 2 * K + 1, 1
    f = np.array([0.5, 0.0, -1.0, 2.0])
    t.begin(f)
    assert np.isnan(t.values[2, 1]) and not t.prior.any() and t.nw[0] == 0
    np.testing.assert_allclose(t.hb, net.B[0] + f @ WB, rtol=0, atol=1e-12)
    with pytest.raises(ValueError, match=r"belief features must have shape \(4,\)"):
        t.begin(np.zeros(3))
    with pytest.raises(ValueError, match=r"WB must have shape \(B, 5\), got \(4, 3\)"):
        LazyNetTable(net, t.SW, t.KW, np.zeros(H), A, True, 0.0, WB=np.zeros((B, 3)))


@pytest.mark.parametrize("quantiles", [[], [0.1, 0.5, 0.9]])
def test_lazy_table_begin_particles_equals_begin_with_the_belief_features(quantiles):
    """The fused particle path (features and table in one compiled call) is begin(belief.features(q, ess=True)),
    and a belief of the wrong width is refused by name."""
    from hybridsa.domains.uav_continuous import make_uav_continuous_problem
    from hybridsa.planners.search.compiled.net import LazyNetTable, LoweredNet

    p = make_uav_continuous_problem(sigma=0.3)
    b = p.prior.update(p.initial_state, 0, p.initial_state, p.initial_state)  # spread, reweighted particles
    f = b.features(quantiles, ess=True)
    rng = np.random.default_rng(1)
    H, B = 6, len(f)
    net = LoweredNet.from_layers(
        [rng.normal(size=(B + 3, H))], [rng.normal(size=H)], rng.normal(size=(H, 3)), rng.normal(size=3), True, 0.0, 1.0
    )
    tables = [
        LazyNetTable(
            net, rng.normal(size=(4, H)), rng.normal(size=(3, H)), np.zeros(H), 2, True, 0.0, WB=rng.normal(size=(B, H))
        )
        for _ in range(2)
    ]
    tables[1].WB[:] = tables[0].WB
    for t in tables:
        t.values[1, 2], t.written[0], t.nw[0] = 3.0, 1 * 3 + 2, 1
    tables[0].begin(f)
    tables[1].begin_particles(b.particles, b.weights, np.asarray(quantiles, dtype=float))
    np.testing.assert_array_equal(tables[1].hb, tables[0].hb)
    assert np.isnan(tables[1].values[1, 2]) and tables[1].nw[0] == 0
    with pytest.raises(ValueError, match="have width .* first layer takes"):
        tables[1].begin_particles(b.particles, b.weights, np.array([0.5, 0.6, 0.7, 0.8]))


@pytest.mark.parametrize("engine", ["compiled", "python"])
def test_reset_loads_the_net_before_the_first_decision(engine):
    """The evaluator's prepare hook: a planner's reset (before an episode) loads the net once and, on the compiled
    engine, takes its lazy table, so the first decision times its search alone; a load that fails fails there."""
    from hybridsa.learn.checkpoint import CheckpointError
    from hybridsa.learn.guide import Guide

    g, loads = _guide(), []

    def load():
        loads.append(1)
        return g

    ev = RootNetValue(Guide(None, None, loader=load))
    cls = CompiledMCTS if engine == "compiled" else MCTS
    planner = cls(GRID.model, MCTSSettings(seed=0, **SET), evaluator=ev)
    assert loads == []  # building a planner loads nothing
    planner.reset()
    assert loads == [1] and ev.guide.net is g.net
    assert (ev._lazy is not None) == (engine == "compiled")
    planner.plan(GRID.initial_state, GRID.prior, 20)
    planner.reset()
    assert loads == [1]
    bad = cls(GRID.model, MCTSSettings(seed=0, **SET), evaluator=RootNetValue(Guide.lazy(None, GRID)))
    with pytest.raises(CheckpointError, match="needs a checkpoint"):
        bad.reset()


def _LAZY_TABLE(ev, lowered):
    """The shared lazy table ``ev``'s last search filled (without resetting it)."""
    from hybridsa.learn.root_leaf import _LAZY

    return next(
        t
        for low, net, t in _LAZY.values()
        if low is lowered and net is ev.guide.net and (t.prior.shape[0] > 1) == ev.prior
    )


def _searches(guide, engine, seeds, settings=SET, sims=300, belief=None):
    Q, V, acts = [], [], []
    for seed in seeds:
        cls = CompiledMCTS if engine == "compiled" else MCTS
        p = cls(GRID.model, MCTSSettings(seed=seed, **settings), evaluator=RootNetValue(guide))
        r = p.plan(GRID.initial_state, belief or GRID.prior, sims)
        Q.append(r.q_values)
        V.append(r.visits / r.visits.sum())
        acts.append(r.action)
    return np.array(Q), np.array(V), np.array(acts)


def test_kernel_reads_the_steps_left_column():
    g = _guide()
    ev = RootNetValue(g)
    ev.bind(GRID.model, 1.0, np.random.default_rng(0))
    ev.start_search(GRID.initial_state, GRID.prior, 2)
    col = np.nan_to_num(ev.compiled_values(lowered_of(GRID.model))[:, 1], nan=1e9)  # 1e9: read where it must not
    st = {**SET, "max_depth": 2}
    a = CompiledMCTS(GRID.model, MCTSSettings(seed=3, **st), evaluator=RootNetValue(g)).plan(0, GRID.prior, 500)
    b = CompiledMCTS(GRID.model, MCTSSettings(seed=3, **st), evaluator=ValueTable(col)).plan(0, GRID.prior, 500)
    np.testing.assert_array_equal(a.q_values, b.q_values)
    np.testing.assert_array_equal(a.visits, b.visits)


def test_python_and_compiled_agree_and_a_shifted_head_is_detected():
    g = _guide()
    py = _searches(g, "python", range(30), sims=200)
    co = _searches(g, "compiled", range(10_000, 10_200), sims=200)
    stats = compare(py, co, GRID.model.num_actions)
    assert stats["z_q"] < Z_MAX and stats["z_visits"] < Z_MAX and stats["p_action"] > ALPHA, stats
    shifted = make_guide(GRID, max_togo=6, value_scale=3.0, value_loc=-1.0)  # the value head up by 3
    shifted = _searches(shifted, "compiled", range(10_000, 10_200), sims=200)
    stats = compare(py, shifted, GRID.model.num_actions)
    assert not (stats["z_q"] < Z_MAX and stats["z_visits"] < Z_MAX), stats


def test_factory_compiles_it_for_polynomial_beliefs_and_refuses_rollouts():
    g = _guide()
    st = MCTSSettings(**SET)
    p = guided_mcts(GRID, 0, st, guide=g, belief_at="root")
    assert isinstance(p, CompiledMCTS)
    r = p.plan(GRID.initial_state, GRID.prior, 200)
    assert r.info["engine"] == "compiled" and np.isfinite(r.q_values[list(GRID.model.actions(0))]).all()
    assert isinstance(guided_mcts(GRID, 0, st, guide=g, belief_at="root", backend="python"), MCTS)
    with pytest.raises(ValueError, match="rollout"):
        guided_mcts(GRID, 0, st, guide=g, belief_at="root", rollout_steps=2)
    with pytest.raises(ValueError, match="belief_at"):
        guided_mcts(GRID, 0, st, guide=g, belief_at="leaf")


def test_joint_model_ids_decode_to_its_states():
    from hybridsa.domains.sequential_tasks import make_sequential_problem

    prob = make_sequential_problem(num_robots=2, num_tasks=3)
    L = lowered_of(prob.model)
    for i in range(L.num_states):
        assert L.state_id(L.state_decoder(i)) == i
    g = make_guide(prob, max_togo=3, value_scale=0.5, value_loc=0.5)
    ev = RootNetValue(g)
    ev.bind(prob.model, 1.0, np.random.default_rng(0))
    ev.start_search(prob.initial_state, prob.prior, 3)
    T = ev.compiled_values(L)
    for i in np.flatnonzero(np.isfinite(T[:, 2])):
        s = L.state_decoder(int(i))
        assert abs(T[i, 2] - ev.evaluate(s, None, 2, np.random.default_rng(0))) < 1e-9


def test_goal_problem_nets_are_asked_with_the_roots_steps_to_go():
    """The trainer records a goal problem's targets with the root's search depth only; leaves ask the same."""
    g = _guide()
    g.meta = {"finite_horizon": False}
    ev = RootNetValue(g)
    ev.bind(GRID.model, 1.0, np.random.default_rng(0))
    ev.start_search(GRID.initial_state, GRID.prior, 6)
    T = ev.compiled_values(lowered_of(GRID.model))
    entries = list(zip(*np.nonzero(np.isfinite(T[:, 1:]))))
    assert len({k for _, k in entries}) == 6  # leaves with 1..5 steps left, and the root (6)
    for s, k in entries:
        assert abs(T[s, k + 1] - g.outputs(int(s), GRID.prior, 6)[0]) < 1e-9
    # The lazy table the kernel fills: a search's entries are the same root-togo values (then a finite-horizon
    # search on the same net re-fills its steps-to-go rows with k itself).
    for finite in (False, True):
        g.meta = {"finite_horizon": finite}
        CompiledMCTS(GRID.model, MCTSSettings(seed=1, **SET), evaluator=RootNetValue(g)).plan(0, GRID.prior, 200)
        lazy = _LAZY_TABLE(RootNetValue(g), lowered_of(GRID.model))
        done = list(zip(*np.nonzero(np.isfinite(lazy.values[:, 1:]))))
        assert len({k for _, k in done}) > 2
        for s, k in done:
            want = g.outputs(int(s), GRID.prior, 6 if not finite else int(k + 1))[0]
            assert abs(lazy.values[s, k + 1] - want) < 1e-9
    g.meta = {"finite_horizon": True}
    assert g.togo(3) == 3 and RootNetValue(g).guide.togo(3) == 3


def test_root_prior_agrees_across_engines_and_moves_the_search():
    """The policy head at the root's belief as PUCT prior: the compiled table and the Python plug-in agree in
    distribution, and a net whose policy head prefers one action changes the visit shares (the prior is used)."""
    g = make_guide(GRID, max_togo=6, value_scale=3.0, value_loc=-4.0)
    g.net.bh[1 + 2] += 4.0  # the policy head prefers action 2
    st = MCTSSettings(**{**SET, "exploration": 20.0})

    def runs(backend, seeds):
        Q, V, acts = [], [], []
        for seed in seeds:
            p = guided_mcts(GRID, seed, st, guide=g, belief_at="root", backend=backend, prior_mix=0.1)
            r = p.plan(GRID.initial_state, GRID.prior, 200)
            Q.append(r.q_values)
            V.append(r.visits / r.visits.sum())
            acts.append(r.action)
        return np.array(Q), np.array(V), np.array(acts)

    py, co = runs("python", range(30)), runs("compiled", range(10_000, 10_200))
    stats = compare(py, co, GRID.model.num_actions)
    assert stats["z_q"] < Z_MAX and stats["z_visits"] < Z_MAX and stats["p_action"] > ALPHA, stats
    uniform = [
        guided_mcts(GRID, s, st, guide=g, belief_at="root", root_prior=False).plan(0, GRID.prior, 200)
        for s in range(10_000, 10_050)
    ]
    share = np.mean([r.visits[2] / r.visits.sum() for r in uniform])
    assert co[1][:, 2].mean() > share + 0.1, (co[1][:, 2].mean(), share)


def test_bad_input_is_refused_naming_the_problem():
    from dataclasses import replace

    from hybridsa.beliefs.categorical import CategoricalBelief
    from hybridsa.learn.root_leaf import _state_table
    from hybridsa.planners.search.compiled.evaluators import lower_evaluator

    g = _guide()
    with pytest.raises(ValueError, match="prior mix"):
        RootNetValue(g, prior_mix=1.5)
    ev = RootNetValue(g)
    ev.bind(GRID.model, 1.0, np.random.default_rng(0))
    with pytest.raises(ValueError, match="before start_search"):
        ev.evaluate(0, None, 2, np.random.default_rng(0))
    ev.start_search(0, CategoricalBelief(np.array([0.5, 0.5])), 3)  # a belief of another type than the net's
    with pytest.raises(ValueError, match="width"):
        ev.compiled_values(lowered_of(GRID.model))
    L = lowered_of(GRID.model)
    ev.start_search(0, GRID.prior, 3)
    with pytest.raises(TypeError, match="state_decoder"):  # ids that are not states, and no way back
        _state_table(object(), replace(L, state_encoder=int), g.encoder)

    class BadShape(RootNetValue):
        def compiled_values(self, lowered):
            return np.zeros((3, 2))

    with pytest.raises(ValueError, match="VALUE_TOGO table must have shape"):
        lower_evaluator(BadShape(g), L)
