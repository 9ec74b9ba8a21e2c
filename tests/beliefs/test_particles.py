"""Tests for the BAMCP-G weights and the BAMCP-PF particle filter."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import stats

from hybridsa.beliefs.particles import (
    ParticleFilter,
    WeightedParticles,
    project_simplex,
    systematic_resample,
    weighted_quantiles,
)
from hybridsa.types import ImpossibleObservation, ModelError
from tests.contracts import assert_raises_impossible, check_belief


def coin(s, a, s2, o, thetas):
    """A coin with P(heads) = θ_0: s2 = 1 is heads, s2 = 2 is impossible for every θ."""
    if s2 == 2:
        return np.zeros(len(thetas))
    return thetas[:, 0] if s2 == 1 else 1.0 - thetas[:, 0]


def flat(s, a, s2, o, thetas):
    return np.ones(len(thetas))


def uniform_prior(rng, m):
    return rng.random((m, 1))


def dirichlet_prior(rng, m):
    return rng.dirichlet(np.ones(3), size=m)


def die(s, a, s2, o, thetas):
    """A three-sided die with face probabilities θ (a point on the simplex)."""
    return thetas[:, s2]


# -- WeightedParticles --------------------------------------------------------------------


def test_weighted_particles_hand_computed_update():
    b = WeightedParticles(coin, np.array([[0.2], [0.5], [0.8]]))
    post = b.update(0, 0, 1)
    np.testing.assert_allclose(post.weights, np.array([0.2, 0.5, 0.8]) / 1.5)
    assert post.log_evidence == pytest.approx(math.log(0.5))
    np.testing.assert_allclose(post.mean(), [0.93 / 1.5])
    m = 0.93 / 1.5
    var = (0.2 * (0.2 - m) ** 2 + 0.5 * (0.5 - m) ** 2 + 0.8 * (0.8 - m) ** 2) / 1.5
    np.testing.assert_allclose(post.var(), [var])
    np.testing.assert_allclose(post.cov(), [[var]])
    assert post.ess == pytest.approx(1.5**2 / (0.04 + 0.25 + 0.64))
    assert b.ess == pytest.approx(3.0)
    # Immutable, and the sample array is shared (BAMCP-G never moves the particles).
    assert post.particles is b.particles and not b.particles.flags.writeable
    np.testing.assert_allclose(b.weights, np.full(3, 1 / 3))
    post2 = post.update(0, 0, 0)  # tails: w ∝ θ(1-θ)
    np.testing.assert_allclose(post2.weights, np.array([0.16, 0.25, 0.16]) / 0.57)
    assert post2.log_evidence == pytest.approx(math.log(0.5) + math.log(0.57 / 1.5))


def test_weighted_particles_contract_and_prior_draw():
    b = WeightedParticles(coin, prior_sampler=uniform_prior, num_particles=500, seed=3)
    check_belief(b, (0, 0, 1))
    b2 = WeightedParticles(coin, prior_sampler=uniform_prior, num_particles=500, seed=3)
    np.testing.assert_array_equal(b.particles, b2.particles)


def test_weighted_particles_matches_beta_posterior():
    b = WeightedParticles(coin, prior_sampler=uniform_prior, num_particles=20000, seed=1)
    for s2 in [1] * 7 + [0] * 3:
        b = b.update(0, 0, s2)
    exact = stats.beta(8, 4)
    assert b.mean()[0] == pytest.approx(exact.mean(), abs=0.01)
    assert b.var()[0] == pytest.approx(exact.var(), rel=0.05)
    # Evidence of the sequence under a uniform prior is B(8, 4) / B(1, 1); the Monte-Carlo
    # standard error of its log with M = 20000 is about 0.0075, so 0.04 is ~5 sigma.
    assert b.log_evidence == pytest.approx(math.log(math.factorial(7) * 6 / math.factorial(11)), abs=0.04)
    xs = b.sample(np.random.default_rng(0), 4000)[:, 0]
    assert stats.kstest(xs, exact.cdf).pvalue > 0.01


def test_deprivation_raises_by_default():
    b = WeightedParticles(coin, np.array([[0.0], [0.0]]))
    err = assert_raises_impossible(b, (0, 0, 1))
    assert err.belief is b and err.observation == 1


def test_deprivation_reinvigorates_with_likelihood_weights():
    b = WeightedParticles(coin, np.zeros((50, 1)), prior_sampler=uniform_prior, seed=0, on_deprivation="reinvigorate")
    post = b.update(0, 0, 1)
    assert post.reinvigorations == 1 and b.reinvigorations == 0
    assert post.particles is not b.particles and np.all(post.particles > 0)
    np.testing.assert_allclose(post.weights, post.particles[:, 0] / post.particles[:, 0].sum())
    assert post.log_evidence == pytest.approx(math.log(post.particles[:, 0].mean()))
    # Deterministic: the same belief updated again gives the same redraw.
    np.testing.assert_array_equal(b.update(0, 0, 1).particles, post.particles)
    # The counter is carried along further updates and adds up.
    post2 = (
        WeightedParticles(coin, np.zeros((5, 1)), prior_sampler=uniform_prior, seed=0, on_deprivation="reinvigorate")
        .update(0, 0, 1)
        .update(0, 0, 0)
    )
    assert post2.reinvigorations == 1


def test_deprivation_reinvigorates_uniform_when_nothing_fits():
    b = WeightedParticles(coin, prior_sampler=uniform_prior, num_particles=10, seed=0, on_deprivation="reinvigorate")
    post = b.update(0, 0, 2)
    assert post.reinvigorations == 1
    np.testing.assert_allclose(post.weights, np.full(10, 0.1))
    assert post.log_evidence == pytest.approx(-math.log(10))
    assert post.update(0, 0, 2).reinvigorations == 2


def test_reinvigorate_needs_prior_and_seed():
    with pytest.raises(ValueError, match="prior_sampler"):
        WeightedParticles(coin, np.zeros((2, 1)), on_deprivation="reinvigorate")
    with pytest.raises(ValueError, match="seed"):
        WeightedParticles(coin, np.zeros((2, 1)), prior_sampler=uniform_prior, on_deprivation="reinvigorate")
    with pytest.raises(ValueError, match="on_deprivation"):
        WeightedParticles(coin, np.zeros((2, 1)), on_deprivation="ignore")


def test_bad_likelihood_is_a_model_error():
    b = WeightedParticles(lambda s, a, s2, o, th: np.ones(3), np.zeros((2, 1)))
    with pytest.raises(ModelError, match="shape"):
        b.update(0, 0, 1)
    b = WeightedParticles(lambda s, a, s2, o, th: -np.ones(len(th)), np.zeros((2, 1)))
    with pytest.raises(ModelError, match=">= 0"):
        b.update(0, 0, 1)


def test_features_hand_quantiles_and_spec():
    b = WeightedParticles(flat, np.array([[0.1, 1.0], [0.2, 2.0], [0.3, 3.0], [0.4, 4.0]]))
    f = b.features()
    assert f.shape == (10,) and f.dtype == np.float32
    np.testing.assert_allclose(f[:2], [0.25, 2.5], rtol=1e-6)
    np.testing.assert_allclose(f[2:4], np.sqrt([0.0125, 1.25]), rtol=1e-6)
    np.testing.assert_allclose(f[4:], [0.1, 1.0, 0.2, 2.0, 0.4, 4.0], rtol=1e-6)
    f2 = b.features({"quantiles": [0.0, 1.0]})
    np.testing.assert_allclose(f2[4:], [0.1, 1.0, 0.4, 4.0], rtol=1e-6)
    assert b.features([0.5]).shape == (6,)
    # Weighted: the 0.5 quantile follows the weights, not the count.
    q = weighted_quantiles(np.array([[0.0], [1.0]]), np.array([0.3, 0.7]), [0.25, 0.5])
    np.testing.assert_allclose(q[:, 0], [0.0, 1.0])


@pytest.mark.parametrize("layout", ["free", "simplex"])
@pytest.mark.parametrize("seed", range(4))
def test_compiled_features_equal_the_numpy_statistics(seed, layout):
    """features() is compiled (particle_summary); it must equal mean, var and weighted_quantiles, ties and dead particles
    included (a wrong tie order or an off-by-one cumulative weight would move a quantile to another particle).
    "simplex": columns (θ, 1 - θ, θ, free), where particle_summary reuses the previous column's order reversed for the
    second and third column and must sort the fourth itself."""
    rng = np.random.default_rng(seed)
    x = rng.random((200, 3))
    if layout == "simplex":
        t = np.round(rng.random(200), 1)  # many ties
        x = np.column_stack([t, 1.0 - t, t, rng.random(200)])
    x[::7] = x[1]  # ties
    w = rng.random(200) ** 3
    w[::5] = 0.0  # dead particles
    w /= w.sum()
    b = WeightedParticles(flat, x)
    b._w, b._logw = w, np.log(w, where=w > 0, out=np.full(200, -np.inf))
    qs = [0.05, 0.5, 0.9, 1.0]
    want = np.concatenate([b.mean(), np.sqrt(b.var()), weighted_quantiles(x, w, qs).ravel()]).astype(np.float32)
    np.testing.assert_allclose(b.features(qs), want, rtol=1e-6, atol=1e-7)
    with_ess = b.features(qs, ess=True)  # the net's layout: the same statistics, then ESS / M unrounded
    np.testing.assert_array_equal(with_ess[:-1], b.features(qs))
    assert with_ess[-1] == pytest.approx(b.ess / 200, rel=1e-12)
    moments = b.features([], ess=True)  # no quantile levels: the moments and the ESS alone
    np.testing.assert_array_equal(moments, np.concatenate([with_ess[: 2 * x.shape[1]], with_ess[-1:]]))


def test_sample_frequencies_follow_weights():
    b = WeightedParticles(coin, np.array([[0.2], [0.5], [0.8]])).update(0, 0, 1)
    xs = b.sample(np.random.default_rng(5), 30000)
    assert xs.shape == (30000, 1) and b.sample(np.random.default_rng(5)).shape == (1,)
    counts = np.array([(xs[:, 0] == v).sum() for v in (0.2, 0.5, 0.8)])
    assert stats.chisquare(counts, 30000 * b.weights).pvalue > 0.01


# -- ParticleFilter -------------------------------------------------------------------------


def test_systematic_resample_counts_are_floor_or_ceil():
    w = np.array([0.05, 0.45, 0.3, 0.2])
    for seed in range(20):
        idx = systematic_resample(w, np.random.default_rng(seed))
        counts = np.bincount(idx, minlength=4)
        assert counts.sum() == 4
        assert np.all((counts == np.floor(4 * w)) | (counts == np.ceil(4 * w)))


def test_filter_is_deterministic_and_immutable():
    def run(seed):
        b = ParticleFilter(coin, prior_sampler=uniform_prior, num_particles=200, seed=seed)
        for s2 in (1, 0, 1, 1):
            b = b.update(0, 0, s2)
        return b

    b1, b2 = run(7), run(7)
    np.testing.assert_array_equal(b1.particles, b2.particles)
    np.testing.assert_array_equal(b1.weights, b2.weights)
    assert b1.log_evidence == b2.log_evidence
    assert not np.array_equal(run(8).particles, b1.particles)
    np.testing.assert_array_equal(b1.update(0, 0, 1).particles, b1.update(0, 0, 1).particles)
    # A Generator seed is accepted and gives the same result as the same Generator state.
    g1 = ParticleFilter(coin, prior_sampler=uniform_prior, num_particles=20, seed=np.random.default_rng(1))
    g2 = ParticleFilter(coin, prior_sampler=uniform_prior, num_particles=20, seed=np.random.default_rng(1))
    np.testing.assert_array_equal(g1.update(0, 0, 1).particles, g2.update(0, 0, 1).particles)


def test_filter_contract_box_and_simplex():
    b = ParticleFilter(coin, prior_sampler=uniform_prior, num_particles=300, seed=0)
    check_belief(b, (0, 0, 1))
    post = b.update(0, 0, 1)
    assert np.all((post.particles >= 0) & (post.particles <= 1))
    d = ParticleFilter(die, prior_sampler=dirichlet_prior, num_particles=300, seed=0, domain="simplex")
    check_belief(d, (0, 0, 2))
    p = d.update(0, 0, 2).particles
    assert np.all(p >= 0) and np.allclose(p.sum(axis=1), 1.0)
    assert d.update(0, 0, 2).mean()[2] > d.mean()[2]


def test_filter_without_jitter_matches_beta_posterior():
    b = ParticleFilter(
        coin, prior_sampler=uniform_prior, num_particles=8000, seed=2, jitter_var=0.0, resample_threshold=0.5
    )
    for s2 in [1, 1, 0, 1, 1, 1, 0, 1]:
        b = b.update(0, 0, s2)
    exact = stats.beta(7, 3)
    assert b.mean()[0] == pytest.approx(exact.mean(), abs=0.01)
    assert b.var()[0] == pytest.approx(exact.var(), rel=0.1)
    xs = b.sample(np.random.default_rng(0), 4000)[:, 0]
    assert stats.kstest(xs, exact.cdf).statistic < 0.05


def test_jitter_adds_sigma_squared_and_resets_weights():
    b = ParticleFilter(flat, prior_sampler=uniform_prior, num_particles=40000, seed=4, domain=None)
    post = b.update(0, 0, 0)
    assert post.ess == pytest.approx(40000)
    assert post.var()[0] - b.var()[0] == pytest.approx(0.01, abs=1e-3)
    assert post.mean()[0] == pytest.approx(b.mean()[0], abs=3e-3)


def test_resample_threshold_controls_resampling():
    b = ParticleFilter(coin, np.linspace(0.05, 0.95, 10)[:, None], seed=0, resample_threshold=0.5)
    mild = b.update(0, 0, 1)  # ESS ≈ 8.2 > 5: weights move, particles stay
    assert mild.particles is b.particles and mild.ess < 10
    np.testing.assert_allclose(mild.weights, mild.particles[:, 0] / mild.particles[:, 0].sum())
    sharp = b
    for _ in range(6):
        sharp = sharp.update(0, 0, 1)
    assert sharp.particles is not b.particles
    always = ParticleFilter(coin, np.linspace(0.05, 0.95, 10)[:, None], seed=0).update(0, 0, 1)
    assert always.ess == pytest.approx(10) and always.particles is not b.particles


def test_transition_sampler_drifts_before_or_after_weighting():
    seen = []

    def record(s, a, s2, o, thetas):
        seen.append(np.array(thetas))
        return np.ones(len(thetas))

    def tire(thetas, s, a, rng):
        return np.minimum(thetas + 0.25, 1.0)

    th = np.array([[0.0], [0.5], [0.9]])
    before = ParticleFilter(record, th, seed=0, jitter_var=0.0, transition_sampler=tire)
    post = before.update(0, 1, 0)
    np.testing.assert_allclose(seen[-1][:, 0], [0.25, 0.75, 1.0])
    np.testing.assert_allclose(np.sort(post.particles[:, 0]), [0.25, 0.75, 1.0])
    after = ParticleFilter(record, th, seed=0, jitter_var=0.0, transition_sampler=tire, drift="after")
    post = after.update(0, 1, 0)
    np.testing.assert_allclose(seen[-1][:, 0], [0.0, 0.5, 0.9])
    np.testing.assert_allclose(np.sort(post.particles[:, 0]), [0.25, 0.75, 1.0])
    with pytest.raises(ModelError, match="transition_sampler"):
        ParticleFilter(flat, th, seed=0, transition_sampler=lambda t, s, a, r: t[:1]).update(0, 0, 0)


def test_filter_deprivation_both_ways():
    b = ParticleFilter(coin, np.zeros((20, 1)), seed=0)
    with pytest.raises(ImpossibleObservation):
        b.update(0, 0, 1)
    r = ParticleFilter(
        coin, np.zeros((20, 1)), seed=0, prior_sampler=uniform_prior, on_deprivation="reinvigorate"
    ).update(0, 0, 1)
    assert r.reinvigorations == 1 and np.all(r.particles >= 0)
    assert r.mean()[0] > 0.5  # reweighted by the heads likelihood before resampling


def test_filter_needs_seed_and_valid_settings():
    with pytest.raises(ValueError, match="seed"):
        ParticleFilter(coin, np.zeros((2, 1)))
    with pytest.raises(ValueError, match="domain"):
        ParticleFilter(coin, np.zeros((2, 1)), seed=0, domain="sphere")
    with pytest.raises(ValueError, match="resample_threshold"):
        ParticleFilter(coin, np.zeros((2, 1)), seed=0, resample_threshold=0.0)


def test_project_simplex_hand_values_and_optimality():
    np.testing.assert_allclose(
        project_simplex(np.array([[0.5, 0.5, 0.5], [2.0, 0.0, 0.0], [0.6, 0.6, -1.0], [0.2, 0.3, 0.5]])),
        [[1 / 3] * 3, [1, 0, 0], [0.5, 0.5, 0.0], [0.2, 0.3, 0.5]],
    )
    rng = np.random.default_rng(0)
    x = rng.normal(0.3, 0.5, (50, 4))
    y = project_simplex(x)
    z = rng.dirichlet(np.ones(4), 200)
    dist_y = np.linalg.norm(x - y, axis=1)
    dist_z = np.linalg.norm(x[:, None, :] - z[None], axis=2)
    assert np.all(dist_y[:, None] <= dist_z + 1e-12)


def test_filter_tracks_drifting_simplex_theta():
    """Ch.6 cont-MOMDP shape: θ = (normal, tired) drifts towards tired after each human action."""

    def tire(thetas, s, a, rng):
        if a != 1:  # only human actions (a = 1) tire the operator
            return thetas
        step = np.clip(rng.normal(0.2, 0.05, len(thetas)), 0.0, None)
        moved = thetas + np.outer(step, [-1.0, 1.0])
        return project_simplex(moved)

    def photo(s, a, s2, o, thetas):
        good = thetas @ np.array([0.9, 0.4])
        return good if s2 == 1 else 1.0 - good

    b = ParticleFilter(photo, np.tile([1.0, 0.0], (400, 1)), seed=0, domain="simplex", transition_sampler=tire)
    check_belief(b, (0, 1, 1))
    tired = [b.mean()[1]]
    for s2 in (1, 0, 1, 0):
        b = b.update(0, 1, s2)
        tired.append(b.mean()[1])
    assert np.all(np.diff(tired) > 0) and 0.5 < tired[-1] <= 1.0
    assert np.allclose(b.particles.sum(axis=1), 1.0) and np.all(b.particles >= 0)
    still = b.update(0, 0, 1)  # an autonomy action: θ only jitters
    assert abs(still.mean()[1] - b.mean()[1]) < 0.1


def test_reinvigorated_belief_still_meets_contract():
    b = WeightedParticles(coin, np.zeros((100, 1)), prior_sampler=uniform_prior, seed=0, on_deprivation="reinvigorate")
    post = b.update(0, 0, 1)
    check_belief(post, (0, 0, 0))
    assert post.features().shape == b.features().shape
