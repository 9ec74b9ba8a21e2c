"""Guided search compiled (hybridsa/planners/search/compiled/guided.py) against its Python reference.

* the kernel's MLP forward pass and prior equal NumpyNet / torch / masked_softmax (1e-9);
* the kernel's node-belief update equals CategoricalBelief.update along random paths;
* the features it builds equal FeatureEncoder's;
* Python-guided and compiled-guided searches on Tiger agree in distribution (root Q, visit
  fractions, chosen action; the checker of tests/planners/test_compiled_equivalence.py), and a
  net with a perturbed value head fails the same check;
* determinism, tree growth and reuse, the factory's back-end choice and refusals.
"""

from __future__ import annotations

import numpy as np
import pytest
import torch

from hybridsa.domains.tiger import make_tiger_problem
from hybridsa.learn.features import FeatureEncoder, FeatureSpec
from hybridsa.learn.guide import Guide
from hybridsa.learn.guided import guided_mcts, lower_guide
from hybridsa.learn.nets import BeliefNet, NetConfig, NumpyNet, masked_softmax
from hybridsa.planners.search.compiled.belief import categorical_update, outcome_probs
from hybridsa.planners.search.compiled.guided import CompiledGuidedMCTS
from hybridsa.planners.search.compiled.net import build_features, forward, masked_prior
from hybridsa.planners.search.compiled.planner import lowered_of
from hybridsa.planners.search.mcts import MCTS, MCTSSettings
from hybridsa.types import ImpossibleObservation
from tests.planners.test_compiled_equivalence import ALPHA, Z_MAX, compare

TIGER = make_tiger_problem(max_steps=6)
SETTINGS = {"max_depth": 6, "exploration": 20.0, "selection": "puct", "final": "visits"}


def make_guide(
    problem, seed=0, hidden=32, layers=2, activation="relu", max_togo=6, value_scale=10.0, value_loc=-2.0
) -> Guide:
    """A randomly initialised BeliefNet behind a Guide (value head scaled to the rewards' size)."""
    enc = FeatureEncoder(problem.model, problem.prior, FeatureSpec(max_togo=max_togo), problem.initial_state)
    torch.manual_seed(seed)
    net = BeliefNet(enc.size, problem.model.num_actions, NetConfig(hidden, layers, activation))
    net.value_scale.fill_(value_scale)
    net.value_loc.fill_(value_loc)
    return Guide(NumpyNet(net), enc)


@pytest.mark.parametrize("layers,activation", [(1, "relu"), (2, "tanh"), (3, "relu")])
def test_kernel_forward_equals_numpy_and_torch(layers, activation):
    g = make_guide(TIGER, seed=layers, hidden=24, layers=layers, activation=activation)
    net, _ = lower_guide(g, lowered_of(TIGER.model))
    torch.manual_seed(layers)
    tnet = BeliefNet(g.net.in_size, 3, NetConfig(24, layers, activation))  # the same init as make_guide
    tnet.value_scale.fill_(10.0)
    tnet.value_loc.fill_(-2.0)
    X = np.random.default_rng(layers).normal(size=(50, g.net.in_size)) * 2.0
    X[:, ::3] = 0.0  # zeros exercise the skipped terms
    tv = tnet.double().value(torch.from_numpy(X)).detach().numpy()
    tl = tnet(torch.from_numpy(X))[1].detach().numpy()
    for i, f in enumerate(X):
        v, logits = forward(net, f)
        v_np, l_np = g.net(f)
        assert abs(v - v_np) < 1e-9 and abs(v - tv[i]) < 1e-9
        np.testing.assert_allclose(logits, l_np, rtol=0, atol=1e-9)
        np.testing.assert_allclose(logits, tl[i], rtol=0, atol=1e-9)
        for legal, mix in [((0, 1, 2), 0.0), ((0, 2), 0.25), ((1,), 0.1)]:
            out = np.concatenate([[0.0], logits])
            got = np.zeros(3)
            masked_prior(out, np.array(legal + (0,) * (3 - len(legal))), len(legal), mix, got)
            want = (1 - mix) * masked_softmax(l_np, legal) + mix / len(legal)
            np.testing.assert_allclose(got[: len(legal)], want, rtol=0, atol=1e-12)


def test_kernel_features_equal_encoder():
    g = make_guide(TIGER)
    _, feats = lower_guide(g, lowered_of(TIGER.model))
    b = TIGER.prior.update(0, 0, 0, 1)
    for togo in (-1, 0, 1, 3, 6, 9):
        f = np.empty(g.encoder.size)
        build_features(feats.state_table, feats.max_togo, 0, b.probs, togo, f)
        np.testing.assert_array_equal(f, g.encoder(0, b, togo))


def _problem(name):
    if name == "tiger":
        return TIGER
    if name == "uav":
        from hybridsa.domains.uav import make_uav_problem

        return make_uav_problem()
    if name == "rocksample_bit_rows":  # RockSample(5, 3) lowered to bit rows (hybridsa/models/lowered.py)
        import dataclasses

        from hybridsa.beliefs.categorical import CategoricalBelief
        from hybridsa.domains.rocksample import RockSample, make_rocksample_problem

        class BitRows(RockSample):
            def lower(self):
                return self.lower_bit_rows()

        base = make_rocksample_problem(5, 3)
        model = BitRows(5, base.model.rocks)
        return dataclasses.replace(base, model=model, prior=CategoricalBelief.uniform(model.num_hidden, model))
    from hybridsa.domains.skill_game import make_skill_game_problem

    return make_skill_game_problem()


@pytest.mark.parametrize("name", ["tiger", "uav", "skill_game", "rocksample_bit_rows"])
def test_kernel_belief_update_equals_categorical_belief(name):
    problem = _problem(name)
    model, L = problem.model, lowered_of(problem.model)
    out_p = outcome_probs(L)
    rng = np.random.default_rng(1)
    import random

    step_rng = random.Random(1)
    checked = 0
    for _ in range(8):  # random paths from the start
        s, b = problem.initial_state, problem.prior
        x = b.sample(rng)  # a hidden index (sample_hidden may give the world's own profile)
        kb = np.array(b.probs)
        for _ in range(15):
            acts = model.actions(s)
            a = acts[rng.integers(len(acts))]
            s2, x, _, done, o = model.step(s, x, a, step_rng)
            post = np.empty(L.num_hidden)
            ok = _update(L, out_p, kb, s, a, s2, o, post)
            b = b.update(s, a, s2, o)
            assert ok
            np.testing.assert_allclose(post, b.probs, rtol=0, atol=1e-9)
            kb, s = post, s2
            checked += 1
            if done:
                break
    assert checked >= 8
    # An observation the belief rules out keeps the parent's belief, as the Python engine does.
    if problem is TIGER:
        point = np.array([1.0, 0.0])
        bad = np.empty(2)
        impossible = [
            (a, s2, o)
            for a in model.actions(0)
            for s2 in range(L.num_states)
            for o in range(L.num_observations)
            if _raises(problem.prior.__class__(point, model), 0, a, s2, o)
        ]
        for a, s2, o in impossible:
            assert not _update(L, out_p, point, 0, a, s2, o, bad)
            np.testing.assert_array_equal(bad, point)


def _update(L, out_p, b, s, a, s2, o, post) -> bool:
    """The kernel's node-belief update on lowered model ``L`` (either row layout: its ``arrays()`` fields)."""
    m = L.arrays()
    rows = (m.row_start, m.row_base, m.row_bit, m.out_s2, m.out_x2, m.out_x_and, m.out_o)
    return categorical_update(m.X, m.A, rows, out_p, b, s, a, s2, o, post)


def _raises(b, s, a, s2, o) -> bool:
    try:
        b.update(s, a, s2, o)
    except ImpossibleObservation:
        return True
    return False


def _searches(problem, guide, backend, seeds, sims=120, settings=SETTINGS, mix=0.1, rollout_steps=0):
    Q, V, acts = [], [], []
    for seed in seeds:
        planner = guided_mcts(
            problem,
            seed,
            MCTSSettings(**settings),
            guide=guide,
            prior_mix=mix,
            backend=backend,
            rollout_steps=rollout_steps,
        )
        res = planner.plan(problem.initial_state, problem.prior, sims, steps_left=settings["max_depth"])
        assert res.info["engine"] == backend
        Q.append(res.q_values)
        V.append(res.visits / res.visits.sum())
        acts.append(res.action)
    return np.array(Q), np.array(V), np.array(acts)


@pytest.fixture(scope="module")
def python_tiger():
    g = make_guide(TIGER)
    return g, _searches(TIGER, g, "python", range(60))


@pytest.mark.parametrize(
    "settings", [SETTINGS, {**SETTINGS, "selection": "ucb1", "exploration": 30.0, "final": "q"}], ids=["puct", "ucb1"]
)
def test_python_and_compiled_guided_agree_in_distribution(python_tiger, settings):
    g, py = python_tiger
    if settings["selection"] != "puct":
        py = _searches(TIGER, g, "python", range(60), settings=settings)
    co = _searches(TIGER, g, "compiled", range(10_000, 10_300), settings=settings)
    stats = compare(py, co, 3)
    assert stats["z_q"] < Z_MAX and stats["z_visits"] < Z_MAX and stats["p_action"] > ALPHA, stats


def test_policy_head_rollouts_agree_in_distribution():
    g = make_guide(TIGER)
    g.net.bh[1 + 1] += 3.0  # a net whose greedy action often opens a door: the rollouts matter
    py = _searches(TIGER, g, "python", range(1000, 1060), rollout_steps=2)
    co = _searches(TIGER, g, "compiled", range(20_000, 20_300), rollout_steps=2)
    stats = compare(py, co, 3)
    assert stats["z_q"] < Z_MAX and stats["z_visits"] < Z_MAX and stats["p_action"] > ALPHA, stats
    base = _searches(TIGER, g, "compiled", range(20_000, 20_300))  # the same net without rollouts
    stats = compare(py, base, 3)
    assert not (stats["z_q"] < Z_MAX and stats["z_visits"] < Z_MAX and stats["p_action"] > ALPHA), stats


@pytest.mark.parametrize("perturb", ["value", "prior"])
def test_checker_detects_a_perturbed_net(python_tiger, perturb):
    _, py = python_tiger
    if perturb == "value":
        other = make_guide(TIGER, value_loc=2.0)  # the value head shifted by 4 (rewards are -1, 10, -100)
    else:
        other = make_guide(TIGER)
        other.net.bh[1 + 2] += 0.5  # one action's logit: the PUCT prior moves
    co = _searches(TIGER, other, "compiled", range(10_000, 10_300))
    stats = compare(py, co, 3)
    assert not (stats["z_q"] < Z_MAX and stats["z_visits"] < Z_MAX and stats["p_action"] > ALPHA), stats


def test_compiled_guided_deterministic_growth_and_reuse():
    g = make_guide(TIGER)
    st = MCTSSettings(seed=7, **SETTINGS)
    arrays = lower_guide(g, lowered_of(TIGER.model))
    runs, forwards = [], []
    for cap, memo in ((4096, 1 << 12), (8, 1)):  # growth from 8 nodes, and no memo, give the same search
        p = CompiledGuidedMCTS(TIGER.model, st, guide=arrays, prior_mix=0.1, capacity=cap, memo_slots=memo)
        r1 = p.plan(0, TIGER.prior, 400, steps_left=6)
        p.advance(0, 1)  # listen, hear the tiger on one side: that subtree is kept
        kept = p.num_nodes
        b1 = TIGER.prior.update(0, 0, 0, 1)
        np.testing.assert_allclose(p.tree.node_belief[0], b1.probs, rtol=0, atol=1e-12)
        r2 = p.plan(0, b1, 300, steps_left=5)
        runs.append(
            (
                r1.q_values,
                r1.visits,
                r2.q_values,
                r2.visits,
                np.array([kept, r2.info["tree_nodes"]]),
                np.array([r2.info["net_calls"]]),
            )
        )
        forwards.append(r2.info["net_forwards"])
    for a, b in zip(*runs):
        np.testing.assert_array_equal(a, b)
    assert runs[0][4][0] > 1 and runs[0][4][1] > runs[0][4][0]
    assert forwards[1] == runs[1][5][0]  # no memo: every network evaluation is a forward pass
    assert 0 < forwards[0] < forwards[1] / 5  # Tiger's beliefs recur: the memo answers most evaluations


def test_backend_choice_and_refusals():
    g = make_guide(TIGER)
    st = MCTSSettings(**SETTINGS)
    assert isinstance(guided_mcts(TIGER, 0, st, guide=g, backend="auto"), CompiledGuidedMCTS)
    assert isinstance(guided_mcts(TIGER, 0, st, guide=g, backend="python"), MCTS)
    assert guided_mcts(TIGER, 0, st, guide=g, rollout_steps=2, backend="auto").rollout_steps == 2
    with pytest.raises(ValueError, match="backend must be one of"):
        guided_mcts(TIGER, 0, st, guide=g, backend="gpu")
    from hybridsa.domains.grid5 import make_grid5_problem

    grid = make_grid5_problem()
    with pytest.raises(ValueError, match="does not compile.*hidden kind 'theta'"):
        guided_mcts(grid, 0, st, guide=g, backend="compiled")
    assert isinstance(guided_mcts(grid, 0, st, guide=g, backend="auto"), MCTS)


def test_memo_finds_what_it_stored_and_keeps_it_when_grown():
    from hybridsa.planners.search.compiled.net_memo import grown, memo_find, memo_store, new_memo

    memo = new_memo(4, 2, 3)
    entries = [(0, 5, np.array([0.3, 0.7])), (1, 5, np.array([0.3, 0.7])), (0, 4, np.array([0.3, 0.7]))]
    for k, (s, togo, b) in enumerate(entries[:2]):
        slot, hit = memo_find(memo[0], memo[2], s, togo, b)
        assert not hit
        memo_store(*memo, slot, s, togo, b, np.full(4, float(k)))
    slot, hit = memo_find(memo[0], memo[2], *entries[2])
    memo_store(*memo, slot, *entries[2], np.full(4, 2.0))
    assert memo[3][0] == 2  # half full: the third entry was refused
    assert grown(memo, 4) is memo  # at its cap
    big = grown(memo, 16)
    assert big[2].shape == (8,) and big[3][0] == 2
    for k, (s, togo, b) in enumerate(entries[:2]):
        slot, hit = memo_find(big[0], big[2], s, togo, b)
        assert hit and np.all(big[1][slot] == k)
    assert not memo_find(big[0], big[2], 0, 5, np.array([0.3, 0.7 + 1e-16]))[1]  # bitwise keys


_PROCESS_SCRIPT = """
from hybridsa.learn.guided import lower_guide
from hybridsa.planners.search.compiled.guided import CompiledGuidedMCTS
from hybridsa.planners.search.compiled.planner import lowered_of
from hybridsa.planners.search.mcts import MCTSSettings
from tests.learn.test_compiled_guided import SETTINGS, TIGER, make_guide
p = CompiledGuidedMCTS(TIGER.model, MCTSSettings(seed=3, **SETTINGS),
                       guide=lower_guide(make_guide(TIGER), lowered_of(TIGER.model)), prior_mix=0.1)
r = p.plan(0, TIGER.prior, 500, steps_left=6)
print(repr(r.q_values.tolist()), r.visits.tolist())
"""


def test_compiled_guided_same_seed_same_search_in_another_process():
    """The kernel's stream is seeded from the planner's numpy stream: a fresh process gives the same search."""
    import os
    import subprocess
    import sys
    from pathlib import Path

    root = Path(__file__).resolve().parents[2]
    env = {**os.environ, "PYTHONPATH": str(root)}
    out = subprocess.run(
        [sys.executable, "-c", _PROCESS_SCRIPT], capture_output=True, text=True, env=env, check=True, cwd=root
    ).stdout
    p = CompiledGuidedMCTS(
        TIGER.model,
        MCTSSettings(seed=3, **SETTINGS),
        guide=lower_guide(make_guide(TIGER), lowered_of(TIGER.model)),
        prior_mix=0.1,
    )
    r = p.plan(0, TIGER.prior, 500, steps_left=6)
    assert out == f"{r.q_values.tolist()!r} {r.visits.tolist()}\n"
