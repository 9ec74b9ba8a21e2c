"""Tests for Bernstein polynomials and the exact polynomial belief (seed Ch.5 HP^2-MDP, Ch.7)."""

from __future__ import annotations

import itertools
import math

import mpmath
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import integrate, stats

from hybridsa.beliefs import (
    BernsteinPoly,
    FactoredPoly,
    PolynomialBelief,
    SamplerSettings,
    certify_range,
    validate_transition_polys,
)
from hybridsa.beliefs.bernstein_ops import project_ols
from hybridsa.types import ImpossibleObservation, ModelError
from tests.contracts import assert_raises_impossible, check_belief

BP = BernsteinPoly


# ----------------------------------------------------------------------------- helpers
def mono_eval(terms, theta):
    """Plain evaluation of the seed's monomial form (independent of the Bernstein code)."""
    return sum(b * math.prod(t**e for t, e in zip(theta, a)) for a, b in terms.items())


def random_positive_terms(rng, dim, maxdeg, total=False):
    """Random monomials with signed coefficients plus a constant that keeps them > 0 on the domain."""
    terms = {}
    ranges = [range(maxdeg + 1)] * dim
    for a in itertools.product(*ranges):
        if (sum(a) if total else max(a)) <= maxdeg and rng.random() < 0.6:
            terms[a] = float(rng.normal())
    neg = sum(-v for v in terms.values() if v < 0)
    zero = (0,) * dim
    terms[zero] = terms.get(zero, 0.0) + neg + 0.2 + (abs(terms[zero]) if zero in terms else 0.0)
    return terms


def quad(f, domain, dim):
    """scipy.integrate.nquad over the box or the simplex (theta_N = 1 - sum)."""
    opts = {"epsabs": 1e-14, "epsrel": 1e-13, "limit": 100}
    if domain == "box":
        return integrate.nquad(lambda *x: f(x), [[0, 1]] * dim, opts=[opts] * dim)[0]
    if dim == 2:
        return integrate.quad(lambda x: f((x, 1 - x)), 0, 1, **opts)[0]
    assert dim == 3
    return integrate.nquad(lambda y, x: f((x, y, 1 - x - y)), [lambda x: [0, 1 - x], [0, 1]], opts=[opts, opts])[0]


def bernoulli_lik(s, a, s2, o):
    """Box likelihood: outcome 1 has probability 0.2 + 0.6 theta_a (a indexes the parameter)."""
    c = [0.0] * DIM[0]
    c[a] = 0.6
    p = BP.linear(0.2, c, "box")
    return p if s2 == 1 else 1.0 - p


DIM = [1]


def simplex_lik(s, a, s2, o):
    """Seed Example 2 style: P(s2) = sum_i P_i(s2) theta_i."""
    table = np.array([[0.7, 0.2, 0.1], [0.1, 0.6, 0.3], [0.2, 0.2, 0.6]])  # row: mixture component
    return BP.linear(0.0, table[:, s2], "simplex")


def beta_mixture_cdf(weights, a, b):
    return lambda x: np.sum(weights[None, :] * stats.beta.cdf(np.asarray(x)[:, None], a[None, :], b[None, :]), axis=1)


# ----------------------------------------------------------------------------- basis maths
def test_monomial_roundtrip_product_and_integrals():
    rng = np.random.default_rng(0)
    for domain, dim in [("box", 1), ("box", 2), ("box", 3), ("simplex", 2), ("simplex", 3)]:
        t1 = random_positive_terms(rng, dim, 2, total=domain == "simplex")
        t2 = random_positive_terms(rng, dim, 2, total=domain == "simplex")
        p, q = BP.from_monomials(t1, domain, dim), BP.from_monomials(t2, domain, dim)
        pts = rng.random((20, dim)) if domain == "box" else rng.dirichlet(np.ones(dim), 20)
        np.testing.assert_allclose(p(pts), [mono_eval(t1, x) for x in pts], rtol=1e-12)
        np.testing.assert_allclose((p * q)(pts), p(pts) * q(pts), rtol=1e-12)
        np.testing.assert_allclose((p - q + 2.0)(pts), p(pts) - q(pts) + 2.0, rtol=1e-12, atol=1e-12)
        up = p.elevate(4)
        np.testing.assert_allclose(up(pts), p(pts), rtol=1e-12)
        back = BP.from_monomials(p.to_monomials(), domain, dim)
        np.testing.assert_allclose(back(pts), p(pts), rtol=1e-11)
        # Seed eq. 5 (box) / eq. 8 (simplex) term by term on the monomial form.
        if domain == "box":
            lit = sum(b * math.prod(1.0 / (e + 1) for e in a) for a, b in t1.items())
        else:
            lit = sum(
                b * math.prod(math.gamma(e + 1) for e in a) / math.gamma(sum(e + 1 for e in a)) for a, b in t1.items()
            )
        assert p.integral() == pytest.approx(lit, rel=1e-12)
    lin = BP.linear(0.4, [0.3], "box")
    np.testing.assert_allclose(lin.coeffs, [0.4, 0.7])  # docs/design.md: 0.4 + 0.3t = 0.4(1-t) + 0.7t


def test_large_degree_product_is_stable():
    # Degrees past the float64 binomial range take the log-space shift-add path.
    p = BP.constant(1.0, "box", 1).elevate(1500)
    q = p * BP.linear(0.4, [0.3])
    x = np.linspace(0, 1, 7)[:, None]
    np.testing.assert_allclose(q(x), 0.4 + 0.3 * x[:, 0], rtol=1e-12)


# ----------------------------------------------------------------------------- contract
@pytest.mark.parametrize("dim", [1, 2])
def test_contract_box(dim):
    DIM[0] = dim
    b = PolynomialBelief("box", dim, likelihood=bernoulli_lik)
    b = b.update(0, 0, 1).update(0, dim - 1, 0)
    check_belief(b, (0, 0, 1))
    assert b.last_sampling_method is None or isinstance(b.last_sampling_method, str)


def test_contract_simplex():
    b = PolynomialBelief("simplex", 3, likelihood=simplex_lik).update(0, 0, 2)
    check_belief(b, (0, 0, 1))


def test_impossible_observation_and_missing_likelihood():
    b = PolynomialBelief("box", 1, likelihood=lambda s, a, s2, o: BP.constant(1.0 if s2 == 0 else 0.0, "box", 1))
    err = assert_raises_impossible(b, (3, 0, 1))
    assert err.state == 3 and err.observation == 1
    with pytest.raises(ImpossibleObservation):
        b.condition(BP.linear(0.0, [0.0]))
    with pytest.raises(ValueError, match="likelihood"):
        PolynomialBelief("box", 1).update(0, 0, 1)


# ----------------------------------------------------------------------------- against quadrature
@pytest.mark.parametrize(
    "domain,dim,deg", [("box", 1, 5), ("box", 2, 3), ("box", 3, 1), ("simplex", 2, 5), ("simplex", 3, 3)]
)
def test_posterior_against_quadrature(domain, dim, deg):
    rng = np.random.default_rng(dim * 7 + deg)
    total = domain == "simplex"
    prior_t, lik_t = random_positive_terms(rng, dim, deg, total), random_positive_terms(rng, dim, 1, total)
    b = PolynomialBelief.from_monomials(prior_t, domain, dim)
    post = b.condition(BP.from_monomials(lik_t, domain, dim))
    z_prior = quad(lambda x: mono_eval(prior_t, x), domain, dim)
    joint = lambda x: mono_eval(prior_t, x) * mono_eval(lik_t, x) / z_prior
    z = quad(joint, domain, dim)
    assert math.exp(post.log_evidence) == pytest.approx(z, rel=1e-8)
    assert post.density.integral() == pytest.approx(1.0, rel=1e-12)
    assert quad(lambda x: post.pdf(np.array(x)), domain, dim) == pytest.approx(1.0, rel=1e-8)
    for i in range(dim):
        m = quad(lambda x, i=i: joint(x) * x[i], domain, dim) / z
        m2 = quad(lambda x, i=i: joint(x) * x[i] ** 2, domain, dim) / z
        assert post.mean()[i] == pytest.approx(m, rel=1e-8)
        assert post.var()[i] == pytest.approx(m2 - m * m, rel=1e-8)
    assert b.expected(BP.from_monomials(lik_t, domain, dim)) == pytest.approx(z, rel=1e-8)


def test_seed_ch7_eq9_variance_from_monomials():
    DIM[0] = 2
    b = PolynomialBelief("box", 2, likelihood=bernoulli_lik)
    for a, s2 in [(0, 1), (1, 0), (0, 1), (1, 1), (0, 0), (1, 1)]:
        b = b.update(0, a, s2)
    terms = b.to_monomial()
    eq9 = []
    for k in range(2):
        sq = sum(beta * math.prod(1 / (a[i] + 1) for i in range(2) if i != k) / (a[k] + 3) for a, beta in terms.items())
        lin = sum(
            beta * math.prod(1 / (a[i] + 1) for i in range(2) if i != k) / (a[k] + 2) for a, beta in terms.items()
        )
        eq9.append(sq - lin**2)
    np.testing.assert_allclose(b.var(), eq9, rtol=1e-9)
    assert b.var().sum() == pytest.approx(sum(eq9), rel=1e-9)  # the seed's scalar var(theta | h)


def test_variance_after_matches_beta_closed_form():
    # Beta(a, b) prior (Bernstein degree a+b-2 basis function), Bernoulli(theta) outcome.
    a, bb = 3, 5
    c = np.zeros(a + bb - 1)
    c[a - 1] = 1.0
    b = PolynomialBelief.from_bernstein(c)
    outs = [BP.linear(0.0, [1.0]), BP.linear(1.0, [-1.0])]
    pa = a / (a + bb)
    bvar = lambda x, y: x * y / ((x + y) ** 2 * (x + y + 1))
    expect = pa * bvar(a + 1, bb) + (1 - pa) * bvar(a, bb + 1)
    np.testing.assert_allclose(b.variance_after(outs), [expect], rtol=1e-12)
    assert b.var()[0] == pytest.approx(bvar(a, bb), rel=1e-12)


# ----------------------------------------------------------------------------- BAMDP-L special case
def test_bamdp_l_is_dirichlet():
    rng = np.random.default_rng(3)
    n_out = 4
    lik = lambda s, a, s2, o: BP.linear(0.0, np.eye(n_out)[s2], "simplex")
    b = PolynomialBelief("simplex", n_out, likelihood=lik)
    obs = rng.integers(0, n_out, 25)
    for s2 in obs:
        b = b.update(0, 0, int(s2))
    alpha = np.bincount(obs, minlength=n_out) + 1.0
    d = stats.dirichlet(alpha)
    np.testing.assert_allclose(b.mean(), d.mean(), rtol=1e-12)
    np.testing.assert_allclose(b.var(), d.var(), rtol=1e-10)
    # Seed eq. 12-13: evidence = prod Gamma(alpha_i) / Gamma(sum alpha) over the uniform normaliser.
    log_ev = (sum(math.lgamma(x) for x in alpha) - math.lgamma(alpha.sum())) + math.lgamma(n_out)
    assert b.log_evidence == pytest.approx(log_ev, rel=1e-12)
    x = rng.dirichlet(np.ones(n_out), 5)
    np.testing.assert_allclose(b.pdf(x), d.pdf(x.T), rtol=1e-10)


def test_bamdp_l_binary_rows_as_factored_box():
    # Several (s, a) rows with two successors each: one theta per row, independent Betas.
    rows = 3
    lik = lambda s, a, s2, o: FactoredPoly({(s,): BP.linear(0.0, [1.0]) if s2 else BP.linear(1.0, [-1.0])}, rows)
    b = PolynomialBelief("box", rows, likelihood=lik, groups=[[i] for i in range(rows)])
    rng = np.random.default_rng(5)
    counts = np.ones((rows, 2))
    for _ in range(40):
        s, s2 = int(rng.integers(rows)), int(rng.integers(2))
        b = b.update(s, 0, s2)
        counts[s, s2] += 1  # Beta(successes + 1, failures + 1)
    beta = stats.beta(counts[:, 1], counts[:, 0])
    np.testing.assert_allclose(b.mean(), beta.mean(), rtol=1e-12)
    np.testing.assert_allclose(b.var(), beta.var(), rtol=1e-10)
    assert b.groups == ((0,), (1,), (2,))


# ----------------------------------------------------------------------------- sampling
def _box_posterior():
    DIM[0] = 2
    b = PolynomialBelief("box", 2, likelihood=bernoulli_lik)
    for a, s2 in [(0, 1), (0, 1), (1, 0), (0, 0), (1, 1), (1, 0), (1, 0)]:
        b = b.update(0, a, s2)
    return b


def test_exact_sampling_ks_box_and_simplex():
    rng = np.random.default_rng(11)
    b = _box_posterior()
    xs = b.sample(rng, 100_000)
    assert b.last_sampling_method == "mixture" and xs.shape == (100_000, 2)
    w = b.density.weights()
    for i in range(2):
        wi = w.sum(axis=1 - i)
        n = wi.size - 1
        k = np.arange(n + 1)
        cdf = beta_mixture_cdf(wi, k + 1.0, n - k + 1.0)
        assert stats.kstest(xs[:, i], cdf).pvalue > 1e-3
        grid = np.linspace(0, 1, 11)
        np.testing.assert_allclose(b.marginal(i).cdf(grid), cdf(grid), atol=1e-12)

    s = PolynomialBelief("simplex", 3, likelihood=simplex_lik)
    for s2 in [0, 2, 2, 1, 0, 2]:
        s = s.update(0, 0, s2)
    xs = s.sample(rng, 100_000)
    assert s.last_sampling_method == "mixture"
    np.testing.assert_allclose(xs.sum(1), 1.0, atol=1e-12)
    p = s.density
    n = p.degree
    idx = np.argwhere(p.valid_mask())
    full = np.concatenate([idx, n - idx.sum(1, keepdims=True)], axis=1)
    wv = p.weights()[p.valid_mask()]
    for i in range(3):  # theta_i ~ sum_alpha w_alpha Beta(alpha_i + 1, n - alpha_i + N - 1)
        cdf = beta_mixture_cdf(wv, full[:, i] + 1.0, n - full[:, i] + 2.0)
        assert stats.kstest(xs[:, i], cdf).pvalue > 1e-3
        np.testing.assert_allclose(s.marginal(i).cdf(np.linspace(0, 1, 9)), cdf(np.linspace(0, 1, 9)), atol=1e-12)


def _signed_2d():
    # (t1 - 0.5)^2 + (t2 - 0.4)^2 + 0.05 > 0, but its degree-2 Bernstein coefficients are signed.
    p = BP.from_monomials({(2, 0): 1, (1, 0): -1, (0, 0): 0.25 + 0.16 + 0.05, (0, 2): 1, (0, 1): -0.8}, "box", 2)
    assert p.min_coeff() < 0
    return p


def test_signed_density_paths_and_mcmc_fallback():
    p = _signed_2d()
    auto = PolynomialBelief("box", 2, density=p)
    auto.sample(np.random.default_rng(0), 10)
    assert auto.last_sampling_method == "elevated-mixture"
    forced = PolynomialBelief("box", 2, density=p, sampler_settings=SamplerSettings(method="mcmc"))
    xs = forced.sample(np.random.default_rng(1), 20_000)
    assert forced.last_sampling_method == "mcmc" and xs.shape == (20_000, 2)
    for i in range(2):
        ks = stats.kstest(xs[:, i], forced.marginal(i).cdf).statistic
        assert ks < 0.02  # looser than the exact samplers: MCMC draws are (weakly) correlated
    np.testing.assert_allclose(xs.mean(0), forced.mean(), atol=0.01)
    uni = PolynomialBelief(
        "box", 2, density=p, sampler_settings=SamplerSettings(method="mcmc", mcmc_proposal="uniform")
    )
    np.testing.assert_allclose(uni.sample(np.random.default_rng(2), 20_000).mean(0), forced.mean(), atol=0.015)


def test_cdf_inversion_1d():
    p = BP.from_monomials({(2,): 1.0, (1,): -1.0, (0,): 0.25 + 1e-3}, "box", 1)  # min 1e-3 at 0.5
    b = PolynomialBelief("box", 1, density=p, sampler_settings=SamplerSettings(max_elevation_steps=1))
    xs = b.sample(np.random.default_rng(4), 50_000)
    assert b.last_sampling_method == "cdf-inversion"
    assert stats.kstest(xs[:, 0], b.cdf).pvalue > 1e-3
    with pytest.raises(ValueError):
        PolynomialBelief("box", 1, density=p, sampler_settings=SamplerSettings(method="mixture")).sample(
            np.random.default_rng(0)
        )


# ----------------------------------------------------------------------------- stability
def _integral_x_a_1mcx_b(a, b, c):
    """int_0^1 x^a (1 - c x)^b dx = 2F1(-b, a+1; a+2; c) / (a+1), in mpmath."""
    return mpmath.hyp2f1(-b, a + 1, a + 2, c) / (a + 1)


def test_2000_updates_stable_and_exact():
    # SeaGrid-style (seed Example 1): four outcomes, each a product of a theta_h and a theta_v factor.
    ch, cv = 0.3, 0.6
    fh = {0: BP.linear(0.0, [ch]), 1: BP.linear(1.0, [-ch])}
    fv = {0: BP.linear(1.0, [-cv]), 1: BP.linear(0.0, [cv])}
    rng = np.random.default_rng(7)
    true = np.array([0.55, 0.35])
    b = PolynomialBelief("box", 2, groups=[[0], [1]])
    counts = np.zeros((2, 2), dtype=int)
    for _ in range(2000):
        h = int(rng.random() < ch * true[0])  # 1: factor 0.3 theta_h
        v = int(rng.random() < cv * true[1])  # 1: factor 0.6 theta_v
        b = b.condition(FactoredPoly({(0,): fh[0] if h else fh[1], (1,): fv[v]}, 2))
        counts[0, h] += 1
        counts[1, v] += 1
    assert np.all(np.isfinite(b.mean())) and np.all(np.isfinite(b.var())) and math.isfinite(b.log_evidence)
    with mpmath.workdps(40):
        ref, log_ev = [], mpmath.mpf(0)
        for i, c in enumerate((ch, cv)):
            # posterior of theta_i is proportional to x^{#(c x) factors} (1 - c x)^{#(1 - c x) factors}
            a_, b_ = int(counts[i, 1]), int(counts[i, 0])
            z0 = _integral_x_a_1mcx_b(a_, b_, c)
            ref.append(float(_integral_x_a_1mcx_b(a_ + 1, b_, c) / z0))
            log_ev += mpmath.log(z0) + a_ * mpmath.log(c)
    np.testing.assert_allclose(b.mean(), ref, atol=1e-6)
    np.testing.assert_allclose(b.mean(), ref, rtol=1e-9)  # in fact far better than required
    assert b.log_evidence == pytest.approx(float(log_ev), rel=1e-9)


def test_dense_coupled_updates_with_degree_cap():
    # A coupling likelihood (0.2 + 0.3 t1 + 0.4 t2 and its complement), 600 updates, capped.
    lik = {1: BP.linear(0.2, [0.3, 0.4]), 0: BP.linear(0.8, [-0.3, -0.4])}
    b = PolynomialBelief("box", 2, degree_cap=12, reduce_to=8, likelihood=lambda s, a, s2, o: lik[s2])
    rng = np.random.default_rng(1)
    for _ in range(600):
        b = b.update(0, 0, int(rng.random() < 0.2 + 0.3 * 0.7 + 0.4 * 0.2))
    assert max(b.degree) <= 12 and np.all(np.isfinite(b.features()))
    assert b.last_reduction is not None and b.last_reduction.method == "positive"
    assert b.density.min_coeff() >= 0 and math.isfinite(b.log_evidence)
    b.sample(np.random.default_rng(0), 100)
    assert b.last_sampling_method == "mixture"


# ----------------------------------------------------------------------------- degree reduction
def _degree40():
    DIM[0] = 1
    b = PolynomialBelief("box", 1, likelihood=bernoulli_lik)
    rng = np.random.default_rng(2)
    for _ in range(40):
        b = b.update(0, 0, int(rng.random() < 0.2 + 0.6 * 0.6))
    assert b.degree == (40,)
    return b


def test_reduce_degree_40_to_12():
    b = _degree40()
    ols, rep = b.reduce_degree(12, "ols")
    assert ols.degree == (12,) and rep.to_degree == (12,)
    # The L2 projection is orthogonal to all degree <= 12 polynomials: mean and variance are exact.
    np.testing.assert_allclose(ols.mean(), b.mean(), atol=1e-10)
    np.testing.assert_allclose(ols.var(), b.var(), atol=1e-10)
    assert math.isfinite(rep.kl_error) and rep.kl_error >= 0 and rep.l2_error > 0
    diff = b.density - ols.density
    assert rep.l2_error == pytest.approx(math.sqrt((diff * diff).integral()), rel=1e-6)
    pos, rep_p = b.reduce_degree(12, "positive")
    assert pos.density.min_coeff() >= 0 and rep_p.negative_mass == 0.0
    np.testing.assert_allclose(pos.mean(), b.mean(), atol=0.02)  # stated tolerance for 'positive'
    assert math.isfinite(rep_p.kl_error) and rep_p.kl_error < 0.1
    assert abs(pos.density.integral() - 1) < 1e-12 and pos.log_evidence == b.log_evidence


def test_ols_matches_seed_eq_5_6_literally():
    rng = np.random.default_rng(9)
    p = BP.from_monomials(random_positive_terms(rng, 1, 8), "box", 1)
    J, Jp = 8, 4
    bj = np.zeros(J + 1)
    for (e,), v in p.to_monomials().items():
        bj[e] = v
    phi = lambda a, b_: np.array([[1.0 / (i + j + 1) for j in range(b_ + 1)] for i in range(a + 1)])
    bjp = bj @ phi(J, Jp) @ np.linalg.inv(phi(Jp, Jp))  # seed eq. 5.6
    q = project_ols(p, Jp)
    x = np.linspace(0, 1, 9)
    np.testing.assert_allclose(q(x[:, None]), np.polynomial.polynomial.polyval(x, bjp), rtol=1e-8, atol=1e-10)


def test_reduce_2d_and_simplex():
    b = _box_posterior()
    for s2 in [1, 0, 1, 1, 0, 1]:
        b = b.update(0, 0, s2).update(0, 1, 1 - s2)
    r, rep = b.reduce_degree(3, "ols")
    assert r.degree == (3, 3) and math.isfinite(rep.kl_error)
    np.testing.assert_allclose(r.mean(), b.mean(), atol=1e-10)
    r2, rep2 = b.reduce_degree((3, 2), "positive")
    assert rep2.to_degree == (3, 2) and rep2.kl_error >= 0
    assert r2.degree == (3, 2) and r2.density.min_coeff() >= 0
    s = PolynomialBelief("simplex", 3, likelihood=simplex_lik)
    for s2 in [0, 2, 2, 1, 0, 2, 2, 0]:
        s = s.update(0, 0, s2)
    so, rep_s = s.reduce_degree(4, "ols")
    np.testing.assert_allclose(so.mean(), s.mean(), atol=1e-10)
    sp, _ = s.reduce_degree(4, "positive")
    assert sp.degree == 4 and sp.density.min_coeff() >= 0 and math.isfinite(rep_s.kl_error)


# ----------------------------------------------------------------------------- features
def test_features_fixed_length():
    b0 = PolynomialBelief("box", 2, groups=[[0], [1]])
    b1 = b0.condition(BP.linear(0.1, [0.5, 0.3]))  # couples the groups -> merged
    assert b1.groups == ((0, 1),)
    b2 = _box_posterior()
    f = [x.features() for x in (b0, b1, b2, _box_posterior().reduce_degree(1, "ols")[0])]
    assert len({x.shape for x in f}) == 1 and all(np.all(np.isfinite(x)) for x in f)
    assert f[0][:-4].sum() == pytest.approx(1.0)
    np.testing.assert_allclose(f[2][-4:-2], b2.mean())
    s = PolynomialBelief("simplex", 3, likelihood=simplex_lik)
    assert s.features(3).shape == s.update(0, 0, 1).update(0, 0, 2).features(3).shape == (10 + 6,)


# ----------------------------------------------------------------------------- factored
def test_factored_matches_dense():
    fh = [BP.linear(0.3, [0.5]), BP.linear(0.7, [-0.5])]
    fv = [BP.from_monomials({(0,): 0.2, (2,): 0.6}, "box", 1), BP.from_monomials({(0,): 0.8, (2,): -0.6}, "box", 1)]
    fac = PolynomialBelief("box", 2, groups=[[0], [1]])
    dense = PolynomialBelief("box", 2)
    rng = np.random.default_rng(0)
    for _ in range(15):
        L = FactoredPoly({(0,): fh[int(rng.integers(2))], (1,): fv[int(rng.integers(2))]}, 2)
        fac, dense = fac.condition(L), dense.condition(L)
    assert fac.groups == ((0,), (1,)) and dense.groups == ((0, 1),)
    np.testing.assert_allclose(fac.mean(), dense.mean(), rtol=1e-12)
    np.testing.assert_allclose(fac.cov(), dense.cov(), rtol=1e-10, atol=1e-15)
    assert fac.log_evidence == pytest.approx(dense.log_evidence, rel=1e-12)
    x = rng.random((5, 2))
    np.testing.assert_allclose(fac.pdf(x), dense.pdf(x), rtol=1e-10)
    np.testing.assert_allclose(fac.density.coeffs, dense.density.coeffs, rtol=1e-10, atol=1e-14)
    outs = [FactoredPoly({(0,): fh[i], (1,): fv[j]}, 2) for i in range(2) for j in range(2)]
    np.testing.assert_allclose(fac.variance_after(outs), dense.variance_after(outs), rtol=1e-10)
    # A coupling factor merges the groups and stays equal to the dense update.
    c = BP.linear(0.1, [0.4, 0.5])
    np.testing.assert_allclose(fac.condition(c).mean(), dense.condition(c).mean(), rtol=1e-12)
    assert fac.condition(c).groups == ((0, 1),)


# ----------------------------------------------------------------------------- model validation
@st.composite
def valid_rows(draw):
    domain, dim = draw(st.sampled_from([("box", 1), ("box", 2), ("simplex", 3)]))
    deg = draw(st.integers(1, 3))
    k = draw(st.integers(2, 3))
    seed = draw(st.integers(0, 2**31 - 1))
    rng = np.random.default_rng(seed)
    shape = (deg + 1,) * (dim if domain == "box" else dim - 1)
    # Non-negative Bernstein coefficients that sum to 1 entrywise: a valid row for every theta.
    c = rng.dirichlet(np.full(k, 0.7), size=shape)  # shape + (k,)
    polys = {j: BP(c[..., j], domain, dim) for j in range(k)}
    obs = [int(x) for x in rng.integers(0, k, draw(st.integers(1, 8)))]
    return domain, dim, polys, obs, seed


@settings(max_examples=25, deadline=None)
@given(valid_rows())
def test_valid_models_give_normalised_nonnegative_posteriors(case):
    domain, dim, polys, obs, _ = case
    validate_transition_polys({(0, 0): polys})
    b = PolynomialBelief(domain, dim, likelihood=lambda s, a, s2, o: polys[s2])
    for s2 in obs:
        b = b.update(0, 0, s2)
    assert b.density.integral() == pytest.approx(1.0, rel=1e-12)
    assert b.density.min_coeff() >= 0.0 and b.log_evidence <= 1e-12
    np.testing.assert_allclose(sum(b.expected(p) for p in polys.values()), 1.0, rtol=1e-12)


@settings(max_examples=25, deadline=None)
@given(valid_rows(), st.floats(1e-3, 0.5), st.booleans())
def test_invalid_models_are_rejected(case, delta, keep_sum):
    domain, dim, polys, _, _ = case
    c0, c1 = polys[0].coeffs.copy(), polys[1].coeffs.copy()
    corner = (0,) * c0.ndim  # a vertex: the coefficient there is the value there
    if keep_sum:  # still sums to 1, but outcome 0 leaves [0, 1] at the vertex
        shift = c0[corner] + delta
        c0[corner] -= shift
        c1[corner] += shift
        bad = {**polys, 0: BP(c0, domain, dim), 1: BP(c1, domain, dim)}
        match = "leaves"
    else:
        c0[corner] += delta
        bad = {**polys, 0: BP(c0, domain, dim)}
        match = "sum to 1"
    with pytest.raises(ModelError, match=match) as err:
        validate_transition_polys({("s7", 2): bad})
    assert "('s7', 2)" in str(err.value)


def test_validation_subdivides_inconclusive_bounds():
    # p = 2 (t - 1/2)^2 lies in [0, 1/2] but has a negative Bernstein coefficient.
    p = BP.from_monomials({(2,): 2.0, (1,): -2.0, (0,): 0.5}, "box", 1)
    assert p.min_coeff() < 0
    validate_transition_polys({(0, 0): {"a": p, "b": 1.0 - p}})
    ok, amount, pt = certify_range(p - 0.01, 0.0, 1.0)
    assert not ok and amount == pytest.approx(0.01) and pt is not None and abs(pt[0] - 0.5) < 0.1
    seagrid = {
        "stay": FactoredPoly({(0,): BP.linear(0, [0.3]), (1,): BP.linear(1, [-0.6])}, 2),
        "west": FactoredPoly({(0,): BP.linear(1, [-0.3]), (1,): BP.linear(1, [-0.6])}, 2),
        "north": FactoredPoly({(0,): BP.linear(0, [0.3]), (1,): BP.linear(0, [0.6])}, 2),
        "nw": FactoredPoly({(0,): BP.linear(1, [-0.3]), (1,): BP.linear(0, [0.6])}, 2),
    }
    validate_transition_polys({((3, 4), "west"): seagrid})  # seed Example 1
