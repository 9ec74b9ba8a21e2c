"""Tests for the BAMDP-L Dirichlet counts and the BA-MOMDP joint belief."""

from __future__ import annotations

import itertools
import math
import random
from collections import defaultdict

import numpy as np
import pytest
from scipy import stats

from hybridsa.beliefs.dirichlet import BAMOMDPBelief, BAMOMDPSample, DirichletCounts, TransitionSample
from hybridsa.types import ModelError
from tests.contracts import assert_raises_impossible, check_belief

SUPPORT = {(0, 0): ["a", "b", "c"], (0, 1): ["a", "b"], (1, 0): ["c"]}


# -- DirichletCounts ----------------------------------------------------------------------


def test_counts_hand_computed_posterior_and_evidence():
    b = DirichletCounts(SUPPORT)
    post = b.update(0, 0, "b").update(0, 0, "b").update(0, 0, "c")
    assert post.counts(0, 0) == {"a": 1.0, "b": 3.0, "c": 2.0}
    assert post.predictive(0, 0) == pytest.approx({"a": 1 / 6, "b": 3 / 6, "c": 2 / 6})
    assert post.predictive(0, 1) == pytest.approx({"a": 0.5, "b": 0.5})
    np.testing.assert_allclose(post.mean(), [1 / 6, 3 / 6, 2 / 6, 0.5, 0.5, 1.0])
    a0 = 6.0
    np.testing.assert_allclose(post.var()[:3], [a * (a0 - a) / (a0**2 * (a0 + 1)) for a in (1, 3, 2)])
    np.testing.assert_allclose(post.var()[3:], [1 / 12, 1 / 12, 0.0])
    # Dirichlet-multinomial sequence probability: 1/3 · 2/4 · 1/5.
    assert post.log_evidence == pytest.approx(math.log(1 / 3 * 2 / 4 * 1 / 5))
    assert b.counts(0, 0) == {"a": 1.0, "b": 1.0, "c": 1.0} and b.log_evidence == 0.0
    f = post.features()
    assert f.shape == (6 + 3,) and f.dtype == np.float32
    np.testing.assert_allclose(f[6:], np.log1p([6.0, 2.0, 1.0]), rtol=1e-6)


def test_counts_prior_and_row_tying():
    b = DirichletCounts(SUPPORT, prior={(0, 1): [3.0, 1.0]})
    assert b.predictive(0, 1) == pytest.approx({"a": 0.75, "b": 0.25})
    assert b.predictive(0, 0) == pytest.approx({"a": 1 / 3, "b": 1 / 3, "c": 1 / 3})
    # Every action of state 0 shares one row: its counts pool.
    tied = DirichletCounts({0: ["x", "y"]}, prior=0.5, row_key=lambda s, a: s)
    post = tied.update(0, 0, "x").update(0, 1, "x").update(0, 2, "y")
    assert post.counts(0, 7) == {"x": 2.5, "y": 1.5}
    with pytest.raises(ModelError, match="> 0"):
        DirichletCounts(SUPPORT, prior=0.0)


def test_counts_impossible_and_undeclared():
    b = DirichletCounts(SUPPORT)
    err = assert_raises_impossible(b, (0, 1, "c"))
    assert "support" in str(err) and err.observation == "c"
    with pytest.raises(ModelError, match="no Dirichlet row"):
        b.update(5, 0, "a")


def test_counts_contract_and_sampling_moments():
    b = DirichletCounts(SUPPORT).update(0, 0, "a")
    check_belief(b, (0, 0, "b"))
    post = b.update(0, 0, "b").update(0, 0, "b")  # alpha (0, 0) = [2, 3, 1]
    xs = post.sample(np.random.default_rng(1), 4000)
    assert isinstance(xs[0], TransitionSample)
    p_a = np.array([x.distribution(0, 0)["a"] for x in xs])
    assert stats.kstest(p_a, stats.beta(2, 4).cdf).pvalue > 0.01
    flat = np.array([np.concatenate([x.probs[0], x.probs[1, :2], x.probs[2, :1]]) for x in xs])
    np.testing.assert_allclose(flat.mean(axis=0), post.mean(), atol=0.01)
    np.testing.assert_allclose(flat.var(axis=0), post.var(), rtol=0.1, atol=1e-4)
    assert np.all(xs[0].probs[1, 2:] == 0) and np.all(xs[0].probs[2, 1:] == 0)


def test_transition_sample_steps_with_its_probabilities():
    t = DirichletCounts(SUPPORT).sample(np.random.default_rng(3))
    d = t.distribution(0, 0)
    assert set(d) == {"a", "b", "c"} and sum(d.values()) == pytest.approx(1.0)
    rng = random.Random(0)
    draws = [t.step(0, 0, rng) for _ in range(20000)]
    counts = [draws.count(k) for k in "abc"]
    assert stats.chisquare(counts, [20000 * d[k] for k in "abc"]).pvalue > 0.01
    assert t.step(1, 0, rng) == "c"


# -- BAMOMDPBelief --------------------------------------------------------------------------


def two_level(s, a, s2, i):
    """P(s2 = 1 | θ̃ = i) = [0.2, 0.7][i]."""
    p = (0.2, 0.7)[i]
    return p if s2 == 1 else 1.0 - p


def flat_obs(s, a, s2, i):
    return 1.0


def test_bamomdp_one_step_by_hand():
    b = BAMOMDPBelief(two_level, [0.0, 1.0], [0.6, 0.4])
    post = b.update(0, 0, 1)
    assert post.log_evidence == pytest.approx(math.log(0.4))  # 0.6·0.2 + 0.4·0.7
    got = {(i, tuple(c.ravel())): w for i, c, w in post.hypotheses}
    # Pre-transition posterior (0.3, 0.7); each θ̃ → θ̃' with the uniform-prior predictive 1/2.
    assert got == pytest.approx(
        {(0, (1, 0, 0, 0)): 0.15, (1, (0, 1, 0, 0)): 0.15, (0, (0, 0, 1, 0)): 0.35, (1, (0, 0, 0, 1)): 0.35}
    )
    np.testing.assert_allclose(post.marginal(), [0.5, 0.5])
    # E[φ]: row 0 is Dir(2,1) w.p. 0.15, Dir(1,2) w.p. 0.15, Dir(1,1) w.p. 0.7.
    e_phi = post.expected_phi()[0]
    assert e_phi[0, 0] == pytest.approx(0.15 * 2 / 3 + 0.15 * 1 / 3 + 0.7 * 0.5)
    # A second step reads the counts: from (0, {0→0}) the move 0→0 has predictive 2/3.
    post2 = post.update(0, 0, 0)
    z2 = 0.5 * 0.8 + 0.5 * 0.3  # marginal (0.5, 0.5) times P(s2 = 0 | θ̃)
    assert post2.log_evidence == pytest.approx(math.log(0.4 * z2))
    got2 = {(i, tuple(c.ravel())): w for i, c, w in post2.hypotheses}
    assert got2[(0, (2, 0, 0, 0))] == pytest.approx(0.15 * 0.8 * 2 / 3 / z2)


def test_bamomdp_top_k_truncation_reports_dropped_mass():
    b = BAMOMDPBelief(two_level, [0.0, 1.0], [0.6, 0.4], top_k=2)
    post = b.update(0, 0, 1)
    assert post.num_hypotheses == 2 and post.dropped_mass == pytest.approx(0.3)
    assert sorted(w for _, _, w in post.hypotheses) == pytest.approx([0.5, 0.5])
    assert {(i, tuple(c.ravel())) for i, c, _ in post.hypotheses} == {(0, (0, 0, 1, 0)), (1, (0, 0, 0, 1))}
    three = BAMOMDPBelief(two_level, [0.0, 1.0], [0.6, 0.4], top_k=3).update(0, 0, 1)
    assert three.num_hypotheses == 3 and three.dropped_mass == pytest.approx(0.15)
    assert sorted(w for _, _, w in three.hypotheses) == pytest.approx([0.15, 0.35, 0.35] / np.float64(0.85))
    nxt = post.update(0, 0, 1)
    assert nxt.total_dropped_mass == pytest.approx(0.3 + nxt.dropped_mass) and nxt.num_hypotheses == 2


def brute_force(obs, b0, steps, k, prior=1.0):
    """Enumerate every hidden path; group by (end θ̃, transition counts)."""
    out = defaultdict(float)
    for path in itertools.product(range(k), repeat=len(steps)):
        for start in range(k):
            w, cur, counts = b0[start], start, np.zeros((k, k), dtype=int)
            for (s, a, s2), nxt in zip(steps, path):
                alpha = prior + counts[cur]
                w *= obs(s, a, s2, cur) * alpha[nxt] / alpha.sum()
                counts[cur, nxt] += 1
                cur = nxt
            if w > 0:
                out[(cur, tuple(counts.ravel()))] += w
    z = sum(out.values())
    return {key: v / z for key, v in out.items()}, z


def test_bamomdp_merges_equal_hypotheses():
    b = BAMOMDPBelief(flat_obs, [0.0, 1.0], [1.0, 0.0])
    post = b.update(0, 0, 0).update(0, 0, 0).update(0, 0, 0)
    # Eight hidden paths from θ̃ = 0; 0→0→1→0 and 0→1→0→0 share counts {00, 01, 10} and end.
    assert post.num_hypotheses == 7
    got = {(i, tuple(c.ravel())): w for i, c, w in post.hypotheses}
    assert got[(0, (1, 1, 1, 0))] == pytest.approx(1 / 12 + 1 / 12)
    assert sum(got.values()) == pytest.approx(1.0)


def test_bamomdp_matches_exhaustive_enumeration():
    obs = lambda s, a, s2, i: (0.1, 0.5, 0.8)[i] if s2 == 1 else (0.9, 0.5, 0.2)[i]
    steps = [(0, 0, 1), (1, 0, 1), (1, 0, 0), (0, 0, 1)]
    b0 = [0.5, 0.3, 0.2]
    b = BAMOMDPBelief(obs, [0.0, 0.5, 1.0], b0, prior=0.5)
    for st in steps:
        b = b.update(*st)
    exact, z = brute_force(obs, b0, steps, 3, prior=0.5)
    got = {(i, tuple(c.ravel())): w for i, c, w in b.hypotheses}
    assert set(got) == set(exact)
    for key, w in exact.items():
        assert got[key] == pytest.approx(w)
    assert b.log_evidence == pytest.approx(math.log(z))


def test_bamomdp_structural_zeros_and_inert_actions():
    # Tiredness never decreases; action 1 (autonomy) leaves θ̃ alone.
    b = BAMOMDPBelief(
        flat_obs,
        [0.0, 0.5, 1.0],
        [0.0, 0.0, 1.0],
        prior=np.triu(np.ones((3, 3))),
        hidden_key=lambda a: 0 if a == 0 else None,
    )
    post = b.update(0, 0, 0)
    assert post.num_hypotheses == 1 and post.marginal()[2] == pytest.approx(1.0)
    up = BAMOMDPBelief(
        flat_obs,
        [0.0, 0.5, 1.0],
        [1.0, 0.0, 0.0],
        prior=np.triu(np.ones((3, 3))),
        hidden_key=lambda a: 0 if a == 0 else None,
    )
    np.testing.assert_allclose(up.update(0, 0, 0).marginal(), [1 / 3, 1 / 3, 1 / 3])
    inert = up.update(0, 1, 0)
    np.testing.assert_allclose(inert.marginal(), [1.0, 0.0, 0.0])
    assert inert.hypotheses[0][1].sum() == 0
    assert up.expected_theta() == pytest.approx(0.0)
    with pytest.raises(ModelError, match="positive entry"):
        BAMOMDPBelief(flat_obs, [0.0, 1.0], prior=np.array([[1.0, 1.0], [0.0, 0.0]]))


def test_bamomdp_impossible_observation():
    obs = lambda s, a, s2, i: 1.0 if s2 == i else 0.0
    b = BAMOMDPBelief(obs, [0.0, 1.0], [1.0, 0.0])
    err = assert_raises_impossible(b, (0, 0, 1))
    assert err.belief is b


def test_bamomdp_vectorised_likelihood_matches_scalar():
    vec = lambda s, a, s2, idx: np.where(s2 == 1, np.array([0.2, 0.7])[idx], 1 - np.array([0.2, 0.7])[idx])
    b1 = BAMOMDPBelief(two_level, [0.0, 1.0], [0.6, 0.4]).update(0, 0, 1).update(0, 0, 0)
    b2 = BAMOMDPBelief(vec, [0.0, 1.0], [0.6, 0.4], vectorised=True).update(0, 0, 1).update(0, 0, 0)
    np.testing.assert_allclose(b1.features(), b2.features())
    assert b1.log_evidence == pytest.approx(b2.log_evidence)


def test_bamomdp_contract_and_sampling():
    b = BAMOMDPBelief(two_level, [0.0, 1.0], [0.6, 0.4], top_k=10)
    check_belief(b, (0, 0, 1))
    post = b.update(0, 0, 1).update(0, 0, 1)
    assert post.features().shape == b.features().shape == (2 + 4 + 2,)
    xs = post.sample(np.random.default_rng(0), 6000)
    assert isinstance(xs[0], BAMOMDPSample)
    idx, phi = xs[0]
    assert idx == xs[0].theta_index
    assert phi.shape == (1, 2, 2) and np.allclose(phi.sum(axis=2), 1.0)
    freq = np.bincount([x.theta_index for x in xs], minlength=2)
    assert stats.chisquare(freq, 6000 * post.marginal()).pvalue > 0.01
    phis = np.array([x.phi for x in xs])
    np.testing.assert_allclose(phis.mean(axis=0), post.expected_phi(), atol=0.01)
    full_var = post.var(include_phi=True)[2:].reshape(1, 2, 2)
    np.testing.assert_allclose(phis.var(axis=0), full_var, rtol=0.1)
    assert post.mean(include_phi=True).shape == (6,)
    # A sample simulates: advance draws θ̃' from its own φ row.
    x = BAMOMDPSample(0, 0.0, np.array([[[0.25, 0.75], [0.0, 1.0]]]), lambda a: 0)
    rng = random.Random(1)
    moves = [x.advance(0, rng).theta_index for _ in range(20000)]
    assert np.mean(moves) == pytest.approx(0.75, abs=0.015)
    assert x.advance(0, rng, thetas=[0.0, 1.0]).theta in (0.0, 1.0)
