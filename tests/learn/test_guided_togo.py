"""Guided search asks a finite-horizon net with the steps left in the *episode*, not in the search.

The search depth is ``min(max_depth, steps_left)``: it limits each simulation.  A finite-horizon net was trained
with the episode's steps to go (hybridsa/learn/selfplay.py records every target with them), so a node ``d`` steps
below the root is asked with ``steps_left - d`` (Guide.start_search), on both engines:

* the Python engine's NetPrior / NetValue and the kernel's net_eval ask the same steps to go at the same nodes
  when ``max_depth < steps_left`` (a recording guide against the kernel's memo keys), with and without policy-head
  rollouts, and the compiled root prior is the policy head at the episode's steps left;
* the engines agree in distribution on such searches;
* on Tiger-40 with the committed net (whose value grows with the steps to go), a one-simulation search with
  ``max_depth = 10`` from the start backs up the value at ``40 - 1`` steps to go, not ``10 - 1``: the old rule
  fails this test;
* the frozen-belief leaf (hybridsa/learn/root_leaf.py) does the same in its Python, eager and lazy forms;
* without ``steps_left`` (a continuing problem) the steps to go stay the search's.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from hybridsa.beliefs.categorical import CategoricalBelief
from hybridsa.domains.tiger import make_tiger_problem
from hybridsa.learn.guide import Guide, load_guide
from hybridsa.learn.guided import guided_mcts
from hybridsa.planners.search.mcts import MCTSSettings
from tests.learn.test_compiled_guided import make_guide
from tests.planners.test_compiled_equivalence import ALPHA, Z_MAX, compare

TIGER = make_tiger_problem(max_steps=12)
TIGER40_NET = Path(__file__).resolve().parents[2] / "results" / "learned" / "tiger40_pi_net.pt"


class RecordingGuide(Guide):
    """A Guide that records every ``(togo, s, belief)`` it is asked about (before its memo)."""

    def __init__(self, guide: Guide):
        super().__init__(guide.net, guide.encoder, guide.cache_size, guide.meta)
        self.asked: set = set()

    def outputs(self, s, belief, togo):
        self.asked.add((int(togo), int(s), tuple(np.round(belief.probs, 9))))
        return super().outputs(s, belief, togo)


def _memo_keys(planner) -> set:
    """The ``(togo, s, belief)`` keys of the compiled planner's network memo (net_memo.py: rows ``[s, togo, b...]``)."""
    keys, _, used, _ = planner._memo
    return {(int(k[1]), int(k[0]), tuple(np.round(k[2:], 9))) for k in keys[used]}


def _both(guide, settings, sims, steps_left, rollout_steps=0, seed=0):
    """One search per engine from Tiger's start: (Python's recorded asks, the compiled planner)."""
    rec = RecordingGuide(guide)
    st = MCTSSettings(**settings)
    py = guided_mcts(TIGER, seed, st, guide=rec, backend="python", prior_mix=0.1, rollout_steps=rollout_steps)
    py.plan(TIGER.initial_state, TIGER.prior, sims, steps_left=steps_left)
    co = guided_mcts(TIGER, seed, st, guide=guide, backend="compiled", prior_mix=0.1, rollout_steps=rollout_steps)
    co.plan(TIGER.initial_state, TIGER.prior, sims, steps_left=steps_left)
    return rec.asked, co


def test_both_engines_ask_the_episodes_steps_left_at_every_node():
    """UCB1 (no prior): every node of depth 1 and 2 of a depth-3 search is expanded on both engines, and each is
    asked with 8 - depth steps to go (the old rule: 3 - depth); the same (togo, state, belief) set on both."""
    g = make_guide(TIGER, max_togo=12)
    settings = {"max_depth": 3, "exploration": 300.0, "selection": "ucb1", "final": "q"}
    asked, co = _both(g, settings, 2000, steps_left=8)
    assert {t for t, _, _ in asked} == {7, 6}
    assert _memo_keys(co) == asked
    # Without steps_left (a continuing problem) the steps to go are the search's, as before.
    asked, co = _both(g, settings, 2000, steps_left=None)
    assert {t for t, _, _ in asked} == {2, 1} and _memo_keys(co) == asked


def test_policy_head_rollouts_count_down_from_the_episodes_steps_left():
    g = make_guide(TIGER, max_togo=12)
    settings = {"max_depth": 4, "exploration": 30.0, "selection": "ucb1", "final": "q"}
    asked, co = _both(g, settings, 300, steps_left=10, rollout_steps=2)
    # nodes at depth 1..3 (togo 9..7), rollouts from them down to the value head at one search step left (togo 7)
    assert {t for t, _, _ in asked} == {9, 8, 7}
    assert {t for t, _, _ in _memo_keys(co)} == {9, 8, 7}


def test_puct_prior_at_the_root_and_below_uses_the_episodes_steps_left():
    g = make_guide(TIGER, max_togo=12)
    settings = {"max_depth": 3, "exploration": 20.0, "selection": "puct", "final": "visits"}
    asked, co = _both(g, settings, 300, steps_left=8)
    assert {t for t, _, _ in asked} == {8, 7, 6}  # the root's prior at 8
    assert {t for t, _, _ in _memo_keys(co)} == {7, 6}  # the kernel's root prior is not memoised: checked next
    acts = list(TIGER.model.actions(TIGER.initial_state))
    want = 0.9 * g.policy(TIGER.initial_state, TIGER.prior, 8, acts) + 0.1 / len(acts)
    old = 0.9 * g.policy(TIGER.initial_state, TIGER.prior, 3, acts) + 0.1 / len(acts)
    np.testing.assert_allclose(co.tree.edge_prior[0, : len(acts)], want, rtol=0, atol=1e-12)
    assert np.abs(want - old).max() > 1e-4  # the net's prior depends on the steps to go: the check has power


@pytest.fixture(scope="module")
def tiger40():
    problem = make_tiger_problem(max_steps=40)
    return problem, load_guide(TIGER40_NET, problem)


@pytest.mark.parametrize("case", ["random_net", "random_net_rollouts", "tiger40_net"])
def test_engines_agree_in_distribution_when_the_episode_outlasts_the_search(case, tiger40):
    """Searches of depth 4 with 12 (a random net) or 40 (Tiger-40's net) steps left agree across the engines.  The
    Tiger-40 net's value grows with the steps to go, so this check has power: a compiled engine on the old rule
    (``max_depth - depth``) gave z_q 6.3 against the Python engine on the new one."""
    if case == "tiger40_net":
        problem, g = tiger40
        steps_left = 40
    else:
        problem, g, steps_left = TIGER, make_guide(TIGER, max_togo=12), 12
    rollout_steps = 2 if case == "random_net_rollouts" else 0
    settings = {"max_depth": 4, "exploration": 20.0, "selection": "puct", "final": "visits"}

    def searches(backend, seeds):
        Q, V, acts = [], [], []
        for seed in seeds:
            p = guided_mcts(
                problem,
                seed,
                MCTSSettings(**settings),
                guide=g,
                backend=backend,
                prior_mix=0.1,
                rollout_steps=rollout_steps,
            )
            res = p.plan(problem.initial_state, problem.prior, 120, steps_left=steps_left)
            assert res.info["engine"] == backend
            Q.append(res.q_values)
            V.append(res.visits / res.visits.sum())
            acts.append(res.action)
        return np.array(Q), np.array(V), np.array(acts)

    stats = compare(searches("python", range(60)), searches("compiled", range(10_000, 10_300)), 3)
    assert stats["z_q"] < Z_MAX and stats["z_visits"] < Z_MAX and stats["p_action"] > ALPHA, stats


@pytest.mark.parametrize("backend", ["python", "compiled"])
def test_tiger40_leaf_is_the_net_at_the_episodes_steps_left(tiger40, backend):
    """One simulation from Tiger-40's start at max_depth 10: the root's one visited edge backs up r + γ V(s', b',
    39), the value head at the new node with 40 - 1 steps to go; with 10 - 1 (the old rule) it is far off."""
    problem, guide = tiger40
    model = problem.model
    st = MCTSSettings(max_depth=10, exploration=20.0, selection="puct", final="visits")
    p = guided_mcts(problem, 0, st, guide=guide, backend=backend)
    res = p.plan(problem.initial_state, problem.prior, 1, steps_left=40)
    (a,) = np.nonzero(res.visits)[0]
    if backend == "python":
        tree = p.tree
        child = next(iter(tree.children[tree.root][list(tree.actions[tree.root]).index(a)].values()))
        s2, b2 = tree.state[child], p._node_belief(child)
    else:
        s2, b2 = int(p.tree.node_state[1]), CategoricalBelief(p.tree.node_belief[1].copy(), model)
    gamma = model.discount
    new, old = (float(guide.outputs(s2, b2, togo)[0]) for togo in (39, 9))
    assert abs(new - old) > 1.0  # the value head depends on the steps to go: the old rule fails below
    rewards = {float(model.R[problem.initial_state, x, a]) for x in range(2)}
    assert min(abs(res.q_values[a] - gamma * new - r) for r in rewards) < 1e-9, (res.q_values[a], new, rewards)
    assert min(abs(res.q_values[a] - gamma * old - r) for r in rewards) > 0.5


def test_root_leaf_tables_and_evaluator_use_the_episodes_steps_left():
    """The frozen-belief leaf (belief_at="root"): its Python value, eager table and lazy table are the net at the
    root's belief with ``k + steps_left - depth`` steps to go (k the search steps left), and the engines agree."""
    from hybridsa.learn.root_leaf import RootNetValue
    from hybridsa.planners.search.compiled.planner import CompiledMCTS, lowered_of
    from hybridsa.planners.search.evaluators import UniformPrior

    g = make_guide(TIGER, max_togo=12)
    L = lowered_of(TIGER.model)
    s0, b = TIGER.initial_state, TIGER.prior.update(0, 0, 0, 1)
    ev = RootNetValue(g, prior=True, prior_mix=0.1)
    ev.bind(TIGER.model, TIGER.model.discount, np.random.default_rng(0))
    ev.start_search(s0, b, 4, steps_left=11)
    rng = np.random.default_rng(0)
    for k in range(1, 5):
        want = float(g.outputs(s0, b, k + 7)[0])
        assert ev.evaluate(s0, None, k, rng) == want
    T = ev.compiled_values(L)
    assert np.isfinite(T[s0, 1:]).all()
    np.testing.assert_allclose(T[s0, 1:], [g.outputs(s0, b, k + 7)[0] for k in range(1, 5)], rtol=0, atol=1e-9)
    P = ev.compiled_prior(L)
    acts = list(TIGER.model.actions(s0))
    np.testing.assert_allclose(P[s0, 4, :3], 0.9 * g.policy(s0, b, 11, acts) + 0.1 / 3, rtol=0, atol=1e-9)
    # The lazy table the compiled engine fills: each entry computed equals the net at k + 7.
    ev2 = RootNetValue(g, prior=True, prior_mix=0.1)
    pl = CompiledMCTS(
        TIGER.model,
        MCTSSettings(seed=1, max_depth=4, selection="puct", exploration=20.0),
        evaluator=ev2,
        prior=UniformPrior(),
    )
    pl.plan(s0, b, 200, steps_left=11)
    table = ev2._lazy[2]  # the search's LazyNetTable (lazy_table would reset it)
    done = np.argwhere(np.isfinite(table.values[:, 1:5]))
    assert len(done)
    for s, k in done:
        want = float(g.outputs(int(s), b, int(k) + 1 + 7)[0])
        assert abs(table.values[s, k + 1] - want) < 1e-9
    # A later search without steps_left is asked with the search's steps again (the table's togo part is redone).
    pl.plan(s0, b, 200)
    table = ev2._lazy[2]
    for s, k in np.argwhere(np.isfinite(table.values[:, 1:5])):
        assert abs(table.values[s, k + 1] - float(g.outputs(int(s), b, int(k) + 1)[0])) < 1e-9


def test_a_search_deeper_than_the_episode_is_refused():
    guide = make_guide(TIGER, max_togo=12)  # meta {}: a finite-horizon net
    guide.start_search(3, steps_left=8)
    assert guide.togo(2) == 7
    guide.start_search(3)  # no steps_left: steps to go count from the search depth
    assert guide.togo(2) == 2
    with pytest.raises(ValueError, match="does not fit in 2 steps left"):
        guide.start_search(3, steps_left=2)
