"""The compiled exact belief (``PolynomialBelief(backend="compiled")``, the default) against the numpy reference.

Random seeded observation sequences per family (dense 2-D box, factored box whose groups merge, 3-simplex)
run through both backends: moments to 1e-12, log-evidence to 1e-10, (reduced) coefficients to 1e-10.
The NNLS kernel is checked against ``scipy.optimize.nnls``; the compiled mixture draws against the exact
moments, with perturbed samplers as controls that the same check must reject.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import nnls as scipy_nnls

from hybridsa.beliefs import BernsteinPoly, FactoredPoly, PolynomialBelief, bernstein, polynomial
from hybridsa.beliefs import bernstein_kernels as bk
from hybridsa.beliefs import bernstein_reduce_kernels as brk
from hybridsa.beliefs.bernstein import bernstein_product
from hybridsa.beliefs.bernstein_ops import gram_root, simplex_gram, to_vec
from hybridsa.types import ImpossibleObservation

BP = BernsteinPoly
SEEDS = range(20)


# ----------------------------------------------------------------------------- random likelihoods
def box_poly(rng, dim: int) -> BernsteinPoly:
    """A random probability polynomial on the box: linear (prob. 1/2) or degree 2 in some variables."""
    if rng.random() < 0.5:
        c = rng.uniform(0.0, 0.8 / dim, dim)
        p = BP.linear(rng.uniform(0.05, 0.2), c)
        return p if rng.random() < 0.5 else 1.0 - p
    shape = tuple(int(rng.integers(1, 4)) for _ in range(dim))
    return BP(rng.uniform(0.02, 1.0, shape))


def simplex_poly(rng, dim: int = 3) -> BernsteinPoly:
    deg = int(rng.integers(1, 3))
    return BP(rng.uniform(0.02, 1.0, (deg + 1,) * (dim - 1)), "simplex", dim)


def both(**kwargs) -> tuple[PolynomialBelief, PolynomialBelief]:
    return PolynomialBelief(backend="python", **kwargs), PolynomialBelief(backend="compiled", **kwargs)


def assert_same(py: PolynomialBelief, cc: PolynomialBelief) -> None:
    assert py.groups == cc.groups and py.degree == cc.degree
    np.testing.assert_allclose(cc.mean(), py.mean(), rtol=0, atol=1e-12)
    np.testing.assert_allclose(cc.var(), py.var(), rtol=0, atol=1e-12)
    np.testing.assert_allclose(cc.cov(), py.cov(), rtol=0, atol=1e-12)
    assert cc.log_evidence == pytest.approx(py.log_evidence, rel=0, abs=1e-10)
    for (g1, p1), (g2, p2) in zip(py.factors, cc.factors):
        assert g1 == g2 and p1.coeffs.shape == p2.coeffs.shape
        np.testing.assert_allclose(p2.coeffs, p1.coeffs, rtol=0, atol=1e-10)


def condition_both(py, cc, lik):
    """Condition both (an observation impossible for one must be impossible for the other)."""
    try:
        new_py = py.condition(lik)
    except ImpossibleObservation:
        with pytest.raises(ImpossibleObservation):
            cc.condition(lik)
        return py, cc
    return new_py, cc.condition(lik)


def run_sequence(py, cc, liks, other_method: str):
    reductions = 0
    for lik in liks:
        py, cc = condition_both(py, cc, lik)
        reductions += py.last_reduction is not None
        assert_same(py, cc)
        assert cc.expected(lik) == pytest.approx(py.expected(lik), rel=1e-12)
    # An explicit reduction with the other method, to a degree below the current one.
    target = max(1, (max(np.atleast_1d(py.degree)) + 1) // 2)
    rp, _ = py.reduce_degree(target, other_method, diagnostics=False)
    rc, _ = cc.reduce_degree(target, other_method, diagnostics=False)
    assert_same(rp, rc)
    return reductions, cc


# ----------------------------------------------------------------------------- families
@pytest.mark.parametrize("seed", SEEDS)
def test_dense_box_2d_matches_python(seed):
    rng = np.random.default_rng([1, seed])
    method = ("ols", "positive")[seed % 2]
    py, cc = both(domain="box", dim=2, degree_cap=6, reduce_to=4 + seed % 2, reduce_method=method)
    liks = [box_poly(rng, 2) for _ in range(10)]
    assert run_sequence(py, cc, liks, ("positive", "ols")[seed % 2])[0] > 0


@pytest.mark.parametrize("seed", SEEDS)
def test_factored_box_with_merging_groups_matches_python(seed):
    rng = np.random.default_rng([2, seed])
    method = ("positive", "ols")[seed % 2]
    groups = [(0,), (1, 2), (3,)]
    py, cc = both(domain="box", dim=4, groups=groups, degree_cap=5, reduce_method=method)
    merge_at = int(rng.integers(3, 7))
    liks = []
    for t in range(9):
        if t == merge_at:  # couples groups (0,) and (1, 2), over a part of the latter, in reverse order
            liks.append(FactoredPoly([((1, 0), box_poly(rng, 2)), ((3,), box_poly(rng, 1))], 4))
        elif t % 3 == 0:  # a factor over part of a group, one over a group in another order
            liks.append(FactoredPoly([((2,), box_poly(rng, 1)), ((0,), box_poly(rng, 1))], 4))
        elif t % 3 == 1:
            liks.append(FactoredPoly([((2, 1), box_poly(rng, 2)), ((3,), box_poly(rng, 1))], 4))
        else:
            liks.append(FactoredPoly([((v,), box_poly(rng, 1)) for v in range(4)], 4))
    reductions, cc = run_sequence(py, cc, liks, ("ols", "positive")[seed % 2])
    assert reductions > 0 and cc.groups == ((3,), (0, 1, 2))  # the merge happened


@pytest.mark.parametrize("seed", SEEDS)
def test_simplex_3_matches_python(seed):
    rng = np.random.default_rng([3, seed])
    method = ("ols", "positive")[seed % 2]
    py, cc = both(domain="simplex", dim=3, degree_cap=6, reduce_to=4, reduce_method=method)
    liks = [simplex_poly(rng) for _ in range(8)]
    assert run_sequence(py, cc, liks, ("positive", "ols")[seed % 2])[0] > 0


def test_dense_box_degree_12_nnls_reduction_matches_python():
    # The benchmark's cap, 2-D degree 12: the NNLS matrix R (a root of the Gram matrix) has condition
    # number 5.2e6, so two backward-stable solvers that round differently (scipy's LAPACK Householder,
    # the kernel's) agree to about cond(R) * eps relative in the coefficients (measured 2e-9), not 1e-10;
    # the moments are smooth functionals of them and agree to 1e-12.
    rng = np.random.default_rng(12)
    py, cc = both(domain="box", dim=2, degree_cap=12, reduce_method="positive")
    cond = np.linalg.cond(brk._positive_box_root((12, 12)))
    assert 1e6 < cond < 1e7
    for t in range(40):
        lik = BP.linear(0.1, rng.uniform(0.1, 0.4, 2))
        py, cc = condition_both(py, cc, lik if t % 2 else 1.0 - lik)
        np.testing.assert_allclose(cc.mean(), py.mean(), rtol=0, atol=1e-12)
        np.testing.assert_allclose(cc.var(), py.var(), rtol=0, atol=1e-12)
        assert cc.log_evidence == pytest.approx(py.log_evidence, rel=0, abs=1e-10)
        c_py, c_cc = py.factors[0][1].coeffs, cc.factors[0][1].coeffs
        np.testing.assert_allclose(c_cc, c_py, rtol=0, atol=20 * cond * np.finfo(float).eps * np.abs(c_py).max())
    assert py.last_reduction is not None and py.degree == (12, 12)


def test_update_and_variance_after_use_the_bound_likelihood():
    def lik(s, a, s2, o):
        p = BP.linear(0.2, [0.3, 0.5])
        return p if s2 else 1.0 - p

    py, cc = both(domain="box", dim=2, likelihood=lik)
    for t in range(7):
        py, cc = py.update(0, 0, t % 3 == 0), cc.update(0, 0, t % 3 == 0)
    assert_same(py, cc)
    outs = [lik(0, 0, True, None), lik(0, 0, False, None)]
    np.testing.assert_allclose(cc.variance_after(outs), py.variance_after(outs), rtol=0, atol=1e-13)
    assert cc.backend == "compiled" and cc.marginal(0).backend == "compiled"
    np.testing.assert_allclose(cc.marginal(1).mean(), py.marginal(1).mean(), atol=1e-13)


def test_the_compiled_default_does_not_run_the_reference_paths(monkeypatch):
    rng = np.random.default_rng(0)  # the likelihoods first: building them multiplies with the reference
    liks = [FactoredPoly([((0,), box_poly(rng, 1)), ((1, 2), box_poly(rng, 2))], 3) for _ in range(5)]
    one, dense = FactoredPoly([((0,), box_poly(rng, 1))], 3), box_poly(rng, 2)

    def forbidden(*args, **kwargs):
        raise AssertionError("the compiled backend ran a numpy reference path")

    for name in ("project_ols", "project_positive", "mixture_draw"):
        monkeypatch.setattr(polynomial, name, forbidden)
    monkeypatch.setattr(PolynomialBelief, "_multiply", forbidden)
    monkeypatch.setattr(bernstein, "bernstein_product", forbidden)  # BernsteinPoly * BernsteinPoly
    for method in ("ols", "positive"):
        b = PolynomialBelief("box", 3, groups=[(0,), (1, 2)], degree_cap=3, reduce_method=method)
        for lik in liks:
            b = b.condition(lik)
        assert b.last_reduction is not None
        b.reduce_degree(2, method, diagnostics=False)
        b.mean(), b.var(), b.expected(one)
    PolynomialBelief("box", 2).condition(dense).sample(np.random.default_rng(0), 5)


def test_impossible_observation_and_bad_backend():
    zero = BP([0.0, 0.0])
    with pytest.raises(ImpossibleObservation):
        PolynomialBelief("box", 1).condition(zero)
    with pytest.raises(ValueError, match="backend"):
        PolynomialBelief("box", 1, backend="numba")
    assert PolynomialBelief("box", 1).backend == "compiled"


# ----------------------------------------------------------------------------- kernels
@pytest.mark.parametrize(
    "domain,sa,sb",
    [
        ("box", (7,), (2,)),
        ("box", (5, 3), (2, 4)),
        ("box", (3, 1, 4), (1, 2, 2)),
        ("box", (3, 2, 2, 2), (2, 3, 1, 2)),
        ("box", (4, 1), (1, 5)),  # outer product: exact
        ("simplex", (5,), (3,)),
        ("simplex", (4, 4), (3, 3)),
        ("simplex", (3, 3, 3), (2, 2, 2)),
    ],
)
def test_product_kernel_matches_reference_product(domain, sa, sb):
    rng = np.random.default_rng(0)
    for signed in (False, True):
        a, b = rng.uniform(-1 if signed else 0.1, 1, sa), rng.uniform(-1 if signed else 0.1, 1, sb)
        if domain == "simplex":
            a, b = BP(a, "simplex").coeffs, BP(b, "simplex").coeffs
        ref = bernstein_product(a, b, domain)
        got, z = bk.product(domain, bk.read_only(a), bk.read_only(b), False)
        if signed:
            np.testing.assert_allclose(got, ref, rtol=0, atol=1e-13 * np.abs(ref).max())
        else:
            np.testing.assert_allclose(got, ref, rtol=1e-13, atol=0)
        dim = len(sa) if domain == "box" else len(sa) + 1
        assert z == pytest.approx(BP(ref, domain, dim).integral(), rel=1e-13)


def test_product_of_high_degrees_falls_back_to_the_shift_add():
    a, b = np.ones(700), np.linspace(1, 2, 500)
    got, _ = bk.product("box", bk.read_only(a), bk.read_only(b), False)
    np.testing.assert_allclose(got, bernstein_product(a, b, "box"), rtol=1e-13)


def _check_nnls(a, b, unique: bool, xtol: float = 1e-10):
    x_ref, r_ref = scipy_nnls(a, b, maxiter=50 * a.shape[1])
    x, r = brk.nnls(a, b, maxiter=50 * a.shape[1])
    assert np.all(x >= 0)
    assert r == pytest.approx(np.linalg.norm(a @ x - b), rel=1e-9, abs=1e-12)
    scale = max(1.0, np.linalg.norm(b))
    assert abs(r**2 - r_ref**2) <= 1e-10 * scale**2  # the objective
    if unique:
        np.testing.assert_allclose(x, x_ref, rtol=0, atol=xtol * max(1.0, np.abs(x_ref).max()))
    # KKT: the gradient a^T (a x - b) is >= 0, and 0 where x > 0
    grad = a.T @ (a @ x - b)
    tol = 1e-9 * scale * max(1.0, np.linalg.norm(a))
    assert np.all(grad >= -tol) and np.all(np.abs(grad[x > 1e-12]) <= tol)


@pytest.mark.parametrize("seed", range(15))
def test_nnls_kernel_matches_scipy_on_random_problems(seed):
    rng = np.random.default_rng([4, seed])
    m, n = int(rng.integers(3, 30)), int(rng.integers(2, 25))
    a, b = rng.normal(size=(m, n)), rng.normal(size=m)
    _check_nnls(a, b, unique=m >= n)
    # rank deficient: fewer independent columns than n, duplicated and zero columns
    r = int(rng.integers(1, max(2, min(m, n))))
    low = rng.normal(size=(m, r)) @ rng.normal(size=(r, n))
    low[:, 0] = low[:, -1]
    low[:, n // 2] = 0.0
    _check_nnls(low, b, unique=False)
    _check_nnls(a, -np.abs(a).sum(1), unique=m >= n)  # mostly at the bound
    _check_nnls(a, np.zeros(m), unique=True)  # x = 0


@pytest.mark.parametrize("deg", [2, 5, 8, 12])
def test_nnls_kernel_matches_scipy_on_the_projection_problems(deg):
    rng = np.random.default_rng(deg)
    # 1-D and 2-D box problems as project_positive builds them, and a 3-simplex one.
    for t in (deg, max(1, deg - 3)):
        m_ax, root = brk._positive_axis(t, deg + 3)
        c = rng.uniform(-0.2, 3.0, deg + 3)
        _check_nnls(root, m_ax @ c, unique=True)
    tgt = (deg, deg - 1)
    c = rng.uniform(-0.2, 3.0, (deg + 2, deg + 1))
    hc, _ = brk._apply_axes(c, [brk._positive_axis(t, s)[0] for t, s in zip(tgt, c.shape)])
    root = brk._positive_box_root(tgt)
    # to 1e-10 up to degree 8; beyond, to cond(R) * eps (R: 4.6e2 at degree 5, 2.4e4 at 8, 5.2e6 at 12)
    _check_nnls(root, hc, unique=True, xtol=max(1e-10, 20 * np.linalg.cond(root) * np.finfo(float).eps))
    m = min(deg, 8)
    p = BP(rng.uniform(-0.1, 2.0, (m + 3, m + 3)), "simplex", 3)
    root, inv_t = gram_root(simplex_gram(m, m, 3))
    _check_nnls(root, inv_t @ (simplex_gram(m, m + 2, 3) @ to_vec(p)), unique=True)


def test_nnls_raises_at_maxiter_like_scipy():
    a = np.random.default_rng(0).normal(size=(20, 15))
    b = a @ np.abs(np.random.default_rng(1).normal(size=15))
    with pytest.raises(RuntimeError, match="Maximum number of iterations"):
        brk.nnls(a, b, maxiter=2)


# ----------------------------------------------------------------------------- sampling
def posterior(domain: str) -> PolynomialBelief:
    rng = np.random.default_rng(5)
    if domain == "box":
        b = PolynomialBelief("box", 2)
        for _ in range(8):
            b = b.condition(box_poly(rng, 2))
    else:
        b = PolynomialBelief("simplex", 3)
        for _ in range(5):
            b = b.condition(simplex_poly(rng))
    assert min(p.min_coeff() for _, p in b.factors) >= 0
    return b


def moments_match(xs: np.ndarray, mean: np.ndarray, var: np.ndarray, k: float = 5.0) -> bool:
    """Sample mean and variance within k standard errors of the exact ones (every coordinate)."""
    n = len(xs)
    m, v = xs.mean(0), xs.var(0)
    se_m = np.sqrt(var / n)
    se_v = np.sqrt(np.maximum(((xs - m) ** 4).mean(0) - v**2, 0.0) / n)
    return bool(np.all(np.abs(m - mean) <= k * se_m) and np.all(np.abs(v - var) <= k * se_v))


@pytest.mark.parametrize("domain", ["box", "simplex"])
def test_compiled_draws_have_the_exact_moments_and_a_perturbed_sampler_does_not(domain):
    b = posterior(domain)
    mean, var = b.mean(), b.var()
    n = 20_000
    xs = b.sample(np.random.default_rng(11), n)
    assert b.last_sampling_method == "mixture" and xs.shape == (n, b.dim)
    assert moments_match(xs, mean, var)
    p = b.factors[0][1]
    c, rng = p.coeffs.ravel(), np.random.default_rng(11)
    if domain == "box":
        shape = bk.shape_array(p.coeffs.shape)
        np.testing.assert_array_equal(bk.mixture_box_kernel(c, shape, np.random.default_rng(11), n, 1.0, 1.0), xs)
        bad = [bk.mixture_box_kernel(c, shape, rng, n, 1.0, 2.0), bk.mixture_box_kernel(c, shape, rng, n, 2.0, 1.0)]
    else:
        idx, alphas = bk.simplex_plan(p.degree, 3)
        np.testing.assert_array_equal(bk.mixture_simplex_kernel(c, idx, alphas, np.random.default_rng(11), n), xs)
        shifted = bk.read_only(np.roll(alphas, 1, axis=0))  # component index shifted by one
        bad = [bk.mixture_simplex_kernel(c, idx, shifted, rng, n)]
    for ys in bad:
        assert not moments_match(ys, mean, var)


@pytest.mark.parametrize("domain", ["box", "simplex"])
def test_same_seed_same_samples_and_the_python_stream(domain):
    cc = posterior(domain)
    py = PolynomialBelief(cc.domain, cc.dim, density=cc.factors[0][1], backend="python")
    r1, r2, r3 = (np.random.default_rng(3) for _ in range(3))
    a, b, c = cc.sample(r1, 500), cc.sample(r2, 500), py.sample(r3, 500)
    np.testing.assert_array_equal(a, b)
    np.testing.assert_allclose(a, c, rtol=1e-15, atol=0)  # the compiled draws consume the generator as numpy does
    assert r1.random() == r3.random()
    assert cc.sample(np.random.default_rng(3)).shape == (cc.dim,)


def test_a_legacy_random_state_still_samples():
    b = posterior("box")
    xs = b.sample(np.random.RandomState(0), 50)
    assert xs.shape == (50, 2) and np.all((xs >= 0) & (xs <= 1))


def test_factored_compiled_sample_and_moments():
    b = PolynomialBelief("box", 3, groups=[(0,), (1, 2)])
    rng = np.random.default_rng(8)
    for _ in range(6):
        b = b.condition(FactoredPoly([((0,), box_poly(rng, 1)), ((1, 2), box_poly(rng, 2))], 3))
    xs = b.sample(np.random.default_rng(1), 20_000)
    assert moments_match(xs, b.mean(), b.var())
    # independent groups: the sample covariance across them is within 5 standard errors of 0
    assert abs(np.cov(xs.T)[0, 1]) < 5 * math.sqrt(b.var()[0] * b.var()[1] / 20_000)
