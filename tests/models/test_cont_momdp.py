"""Cont-MOMDP (seed Ch.6 Def. 4-6, eq. 3-10): drift moments, clip/renormalise, mixture by hand."""

import math
import random

import numpy as np
import pytest
from scipy.stats import norm

from hybridsa.models.cont_momdp import ContMOMDP, clip_renormalise
from hybridsa.planners.search.mcts import MCTS, MCTSSettings
from hybridsa.types import ModelError
from tests.contracts import check_belief, check_planner

# Tiny model: S = 3, state 2 terminal.  From state 0 the two behaviours go to [0, 1, 2] with
# T_1 = [0.2, 0.8, 0] and T_2 = [0.6, 0, 0.4]; the autonomy goes to 2 w.p. 0.5.
T1 = np.array([[0.2, 0.8, 0.0], [0.0, 0.5, 0.5], [0.0, 0.0, 1.0]])
T2 = np.array([[0.6, 0.0, 0.4], [0.0, 0.9, 0.1], [0.0, 0.0, 1.0]])
TA = np.array([[0.5, 0.0, 0.5], [0.0, 0.5, 0.5], [0.0, 0.0, 1.0]])


def tiny(mu=(-0.25, 0.25), sigma=0.0, theta0=(1.0, 0.0)):
    return ContMOMDP(
        np.stack([T1, T2])[:, None],
        np.asarray(mu),
        sigma,
        -np.ones((3, 3)),
        0,
        theta0,
        auto=TA[None],
        terminal=[False, False, True],
    )


def test_mixture_transition_eq3_by_hand():
    m = tiny()
    theta = [0.25, 0.75]
    # Σ θ_i T_i(0, ·) = 0.25 [0.2, 0.8, 0] + 0.75 [0.6, 0, 0.4] = [0.5, 0.2, 0.3]
    assert [m.transition_prob(0, theta, 0, j) for j in range(3)] == pytest.approx([0.5, 0.2, 0.3])
    lik = m.likelihood(0, 0, 1, 1, np.array([[1.0, 0.0], [0.25, 0.75], [0.0, 1.0]]))
    np.testing.assert_allclose(lik, [0.8, 0.2, 0.0])
    np.testing.assert_allclose(m.likelihood(0, 1, 2, 2, np.array([[1.0, 0.0], [0.0, 1.0]])), [0.5, 0.5])
    rng, n = random.Random(3), 20000
    counts = np.zeros(3)
    for _ in range(n):
        counts[m.step(0, theta, 0, rng)[0]] += 1
    # 4 standard errors of a binomial frequency
    np.testing.assert_allclose(counts / n, [0.5, 0.2, 0.3], atol=4 * math.sqrt(0.25 / n))


def test_step_rewards_terminal_and_autonomy_leaves_theta():
    m = tiny(sigma=0.1)
    rng = random.Random(0)
    x = [0.6, 0.4]
    seen = set()
    for _ in range(200):
        s2, x2, r, done, o = m.step(0, x, 1, rng)
        assert x2 is x and r == -1.0 and o == s2 and done == (s2 == 2)
        seen.add(s2)
    assert seen == {0, 2}  # T_auto(0) = [0.5, 0, 0.5]
    assert m.step(2, x, 0, rng) == (2, x, 0.0, True, 2)  # nothing happens in a terminal state


def test_drift_without_noise_is_exact_and_clips():
    m = tiny(mu=(-0.25, 0.25))
    x = [1.0, 0.0]
    assert m.drift(x, 0, 0, random.Random(0)) == pytest.approx([0.75, 0.25])
    assert x == [1.0, 0.0]  # never mutated
    assert m.drift([0.1, 0.9], 0, 0, random.Random(0)) == [0.0, 1.0]  # 1.15 clipped to 1
    # K = 3 without noise: (0.5, 0.5, 0) + (0.3, -0.1, -0.2) = (0.8, 0.4, -0.2) -> clip (0.8, 0.4, 0) -> /1.2
    H = np.stack([T1, T2, T1])[:, None]
    m3 = ContMOMDP(H, np.array([0.3, -0.1, -0.2]), 0.0, -np.ones((3, 3)), 0, [1, 0, 0], auto=TA[None])
    assert m3.drift([0.5, 0.5, 0.0], 0, 0, random.Random(0)) == pytest.approx([2 / 3, 1 / 3, 0.0])
    out = m3.drift_batch(np.array([[0.5, 0.5, 0.0]]), 0, 0, np.random.default_rng(0))
    np.testing.assert_allclose(out, [[2 / 3, 1 / 3, 0.0]])


def test_clip_renormalise_on_the_simplex():
    np.testing.assert_allclose(clip_renormalise(np.array([1.2, -0.1, -0.1])), [1.0, 0.0, 0.0])
    np.testing.assert_allclose(
        clip_renormalise(np.array([[0.7, 0.5, -0.2], [0.2, 0.3, 0.5]])), [[0.7 / 1.2, 0.5 / 1.2, 0.0], [0.2, 0.3, 0.5]]
    )


def test_drift_moments_k2_scalar_and_batch():
    """θ_2' = θ_2 + N(μ_2, σ²) away from the bounds; θ_1' = 1 - θ_2'."""
    m = tiny(mu=(-0.1, 0.1), sigma=0.05)
    n, rng = 20000, random.Random(1)
    t = np.array([m.drift([0.5, 0.5], 0, 0, rng)[1] for _ in range(n)])
    tb = m.drift_batch(np.tile([0.5, 0.5], (n, 1)), 0, 0, np.random.default_rng(1))
    np.testing.assert_allclose(tb.sum(axis=1), 1.0)
    for x in (t, tb[:, 1]):
        assert x.mean() == pytest.approx(0.6, abs=4 * 0.05 / math.sqrt(n))
        assert x.var() == pytest.approx(0.0025, rel=0.05)  # SE of a variance: sqrt(2/n) ≈ 1%


def test_drift_clipping_mass_k2():
    """From θ_2 = 0.95 with Δ ~ N(0.1, 0.1²): P(θ_2' = 1) = P(Δ > 0.05) = Φ(0.5)."""
    m = tiny(mu=(-0.1, 0.1), sigma=0.1)
    n = 20000
    tb = m.drift_batch(np.tile([0.05, 0.95], (n, 1)), 0, 0, np.random.default_rng(2))
    p = norm.cdf(0.5)
    assert np.mean(tb[:, 1] == 1.0) == pytest.approx(p, abs=4 * math.sqrt(p * (1 - p) / n))
    rng = random.Random(2)
    ts = np.array([m.drift([0.05, 0.95], 0, 0, rng)[1] for _ in range(n)])
    assert np.mean(ts == 1.0) == pytest.approx(p, abs=4 * math.sqrt(p * (1 - p) / n))


def test_drift_moments_k3_zero_sum_covariance():
    """Σ = σ² K/(K-1) (I - 11ᵀ/K): variance σ², covariance -σ²/(K-1) = -σ²/2, sum exactly 1."""
    H = np.stack([T1, T2, T1])[:, None]
    mu = np.array([0.1, -0.05, -0.05])
    m3 = ContMOMDP(H, mu, 0.04, -np.ones((3, 3)), 0, [1, 0, 0], auto=TA[None])
    n, th = 20000, np.array([1 / 3, 1 / 3, 1 / 3])
    rng = random.Random(4)
    scal = np.array([m3.drift(th.tolist(), 0, 0, rng) for _ in range(n)])
    batch = m3.drift_batch(np.tile(th, (n, 1)), 0, 0, np.random.default_rng(4))
    want = 0.04**2 * (1.5 * np.eye(3) - 0.5)
    for x in (scal, batch):
        np.testing.assert_allclose(x.sum(axis=1), 1.0)
        np.testing.assert_allclose(x.mean(axis=0), th + mu, atol=4 * 0.04 / math.sqrt(n))
        np.testing.assert_allclose(np.cov(x.T), want, atol=0.06 * 0.04**2)


def test_validation_names_the_offender():
    with pytest.raises(ModelError, match="s=0, a=0 sums to"):
        tiny(mu=(0.1, 0.1))
    bad = np.stack([T1, T2])[:, None].copy()
    bad[1, 0, 1] = [0.0, 0.5, 0.6]
    with pytest.raises(ModelError, match=r"human row \(behaviour=1, a=0, s=1\) sums to 1\.1"):
        ContMOMDP(bad, np.zeros(2), 0.1, np.zeros((3, 3)), 0, [1, 0])
    with pytest.raises(ModelError, match="theta0"):
        tiny(theta0=(0.5, 0.6))
    with pytest.raises(ModelError, match="sigma"):
        tiny(sigma=-1.0)


def test_particle_filter_weighs_with_old_theta_then_drifts():
    """Particles (1,0), (0,1); outcome 0 -> 1 has likelihood 0.8 / 0 (T_2(0, 1) = 0).

    Weighing with θ_t gives evidence 0.5 · 0.8 = 0.4 and keeps only (1, 0), which then drifts by
    μ = (-0.25, 0.25) exactly (σ = 0).  Drifting first would have given 0.5 · (0.6 + 0) = 0.3.
    """
    m = tiny(mu=(-0.25, 0.25), sigma=0.0)
    b = m.particle_belief(2, seed=0, theta0=np.array([[1.0, 0.0], [0.0, 1.0]]))
    post = b.update(0, 0, 1)
    assert post.log_evidence == pytest.approx(math.log(0.4))
    np.testing.assert_allclose(post.particles, [[0.75, 0.25], [0.75, 0.25]])
    # autonomy actions reweigh (here uniformly) but do not move θ
    auto = post.update(1, 1, 2)
    np.testing.assert_allclose(auto.particles, post.particles)


def test_belief_and_planner_contracts():
    m = tiny(sigma=0.1)
    b = m.particle_belief(100, seed=1)
    check_belief(b, (0, 0, 1))
    check_belief(b.update(0, 0, 0), (0, 1, 2))
    check_planner(MCTS(m, MCTSSettings(max_depth=10, exploration=2.0, seed=0)), 0, b, m)


def test_predictive_and_expected_reward_are_the_particle_average():
    """predictive(s, a, b) = Σ_m w_m P(s2 | s, a, θ_m) (eq. 3 is linear in θ), summing to 1; the evidence of an
    outcome equals the particle filter's; the reward is its expectation; the exact solver refuses the keyless
    particle belief by name."""
    from hybridsa.planners.solvers.exact import ExactSolver, NotExplicit

    R = -np.tile(np.arange(1.0, 4.0), (3, 1))  # R(s, s2) = -(s2 + 1)
    m = ContMOMDP(
        np.stack([T1, T2])[:, None],
        np.array([-0.25, 0.25]),
        0.1,
        R,
        0,
        (1.0, 0.0),
        auto=TA[None],
        terminal=[False, False, True],
    )
    b = m.particle_belief(3, seed=0, theta0=np.array([[1.0, 0.0], [0.25, 0.75], [0.0, 1.0]])).update(0, 1, 0)
    b = b.update(0, 0, 0)  # unequal weights
    for a in (0, 1):
        pred = {j: p for j, o, p in m.predictive(0, a, b)}
        want = {j: sum(w * m.transition_prob(0, th, a, j) for th, w in zip(b.particles, b.weights)) for j in range(3)}
        assert sum(pred.values()) == pytest.approx(1.0)
        assert pred == pytest.approx({j: p for j, p in want.items() if p > 1e-15})
        for j, p in pred.items():
            assert math.exp(b.update(0, a, j).log_evidence - b.log_evidence) == pytest.approx(p)
        assert m.expected_reward(0, a, b) == pytest.approx(sum(-(j + 1) * p for j, p in want.items()))
    assert m.expected_reward(2, 0, b) == 0.0  # terminal: nothing happens
    with pytest.raises(NotExplicit, match="ParticleFilter has no canonical key"):
        ExactSolver(m, 0, b, 3)
