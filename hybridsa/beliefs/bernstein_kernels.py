"""Compiled (numba) kernels of the exact Bernstein belief: products, integrals, moments, mixture draws.

The reference implementation is the numpy code of :mod:`hybridsa.beliefs.bernstein` and
:class:`~hybridsa.beliefs.polynomial.PolynomialBelief` (``backend="python"``); these kernels compute the
same quantities for ``backend="compiled"`` without numpy's per-call overhead, which dominated updates of
small groups.  Everything that depends only on degrees (offsets, binomial scales, Dirichlet parameters) is
built once per shape in Python, cached, and passed to the kernels as read-only arrays.

Layouts (as :class:`~hybridsa.beliefs.bernstein.BernsteinPoly`): a coefficient array is passed flat, C order;
box shape ``(n_1+1, ..., n_d+1)``; simplex shape ``(n+1,)*(N-1)`` indexed by the first N-1 entries of the
multi-index, entries with index sum > n are padding (zero).  Degree reductions and NNLS live in
:mod:`hybridsa.beliefs.bernstein_reduce_kernels`.
"""

from __future__ import annotations

import functools
import math
from typing import NamedTuple

import numpy as np
from numba import njit
from scipy.special import gammaln

from hybridsa.beliefs.bernstein import MAX_LOG_SCALE, BernsteinPoly, bernstein_product, log_scale, valid_mask


def read_only(a) -> np.ndarray:
    """A C-contiguous read-only view (a copy if ``a`` is not contiguous): every input array of a kernel is
    read-only, so each kernel compiles one signature; the caller's array keeps its flags."""
    a = np.ascontiguousarray(a)
    if a.flags.writeable:
        a = a.view()
        a.setflags(write=False)
    return a


def basis_integral(domain: str, shape: tuple[int, ...]) -> float:
    """The integral of every basis function of a coefficient array of ``shape`` (as ``BernsteinPoly``)."""
    if domain == "box":
        return float(np.prod([1.0 / s for s in shape]))
    n = shape[0] - 1
    return math.exp(gammaln(n + 1) - gammaln(n + len(shape) + 1))


@functools.lru_cache(maxsize=1024)
def shape_array(shape: tuple[int, ...]) -> np.ndarray:
    """``shape`` as a read-only int64 array, shape (d,)."""
    return read_only(np.array(shape, dtype=np.int64))


class ProductPlan(NamedTuple):
    """Degree-only data of the product of coefficient arrays of shapes ``shape_a`` and ``shape_b``.

    Packed in two read-only arrays (fewer kernel arguments: numba's dispatch costs ~0.1 µs per argument):

    * ``iplan`` int64 ``[Ka, Kb, ia (Ka), oa (Ka), ib (Kb), ob (Kb)]``: ``ia`` the flat indices of a's basis
      entries (all on the box, index sum <= n on the simplex), ``oa`` their offsets in the flat product
      (``sum_d k_d stride_d``); ``ib, ob`` the same for b;
    * ``fplan`` float64 ``[bint, sa (Ka), sb (Kb), uo (O)]``: the product's basis integral, the normalisers
      ``C(n, k)`` (multinomial on the simplex) of a's and b's entries, and ``1 / C(n+m, k)`` of the product
      (0 at padding).

    ``big``: the scaled convolution could overflow (``bernstein.MAX_LOG_SCALE``); the reference shift-add
    is used instead.
    """

    out_shape: tuple[int, ...]
    size: int
    big: bool
    bint: float
    iplan: np.ndarray
    fplan: np.ndarray


@functools.lru_cache(maxsize=4096)
def product_plan(domain: str, shape_a: tuple[int, ...], shape_b: tuple[int, ...]) -> ProductPlan:
    """The :class:`ProductPlan` of ``bernstein_product(a, b, domain)`` for arrays of these shapes."""
    out_shape = tuple(x + y - 1 for x, y in zip(shape_a, shape_b))
    strides = np.ones(len(out_shape), dtype=np.int64)
    for ax in range(len(out_shape) - 2, -1, -1):
        strides[ax] = strides[ax + 1] * out_shape[ax + 1]
    # As bernstein.bernstein_product: an outer product (every axis constant in one factor) is exact, unscaled.
    outer = domain == "box" and all(min(x, y) == 1 for x, y in zip(shape_a, shape_b))
    la, lb, lo = log_scale(domain, shape_a), log_scale(domain, shape_b), log_scale(domain, out_shape)
    big = not outer and float(la.max() + lb.max()) >= MAX_LOG_SCALE
    unscaled = outer or big  # big: the kernel is not used, the scales could overflow

    def side(shape, logs):
        flat = np.flatnonzero(np.isfinite(logs).ravel())
        idx = np.stack(np.unravel_index(flat, shape), axis=1).astype(np.int64)
        scale = np.ones(flat.size) if unscaled else np.exp(logs.ravel()[flat])
        return flat.astype(np.int64), idx @ strides, scale

    ia, oa, sa = side(shape_a, la)
    ib, ob, sb = side(shape_b, lb)
    mask = np.isfinite(lo)
    uo = np.ones(lo.size) if unscaled else np.where(mask, np.exp(np.where(mask, -lo, 0.0)), 0.0).ravel()
    bint = basis_integral(domain, out_shape)
    iplan = np.concatenate([[ia.size, ib.size], ia, oa, ib, ob]).astype(np.int64)
    fplan = np.concatenate([[bint], sa, sb, uo])
    return ProductPlan(out_shape, int(lo.size), big, bint, read_only(iplan), read_only(fplan))


@njit(cache=True)
def product_kernel(a, b, iplan, fplan, out, normalise):
    """Bernstein product by the scaled-coefficient convolution of ``bernstein.bernstein_product`` (direct, no FFT).

    Args:
        a: (A,) flat coefficients of the first factor; b: (B,) of the second.
        iplan, fplan: the packed :class:`ProductPlan` of their shapes.
        out: (O,) overwritten with the flat product coefficients (normalised if asked).
        normalise: divide the product by its integral z when z is positive and finite.

    Returns:
        z, the integral of the (unnormalised) product.
    """
    ka, kb = iplan[0], iplan[1]
    ia, oa = iplan[2 : 2 + ka], iplan[2 + ka : 2 + 2 * ka]
    ib, ob = iplan[2 + 2 * ka : 2 + 2 * ka + kb], iplan[2 + 2 * ka + kb : 2 + 2 * ka + 2 * kb]
    bint = fplan[0]
    sa, sb, uo = fplan[1 : 1 + ka], fplan[1 + ka : 1 + ka + kb], fplan[1 + ka + kb :]
    out[:] = 0.0
    bs = np.empty(kb)
    for j in range(kb):
        bs[j] = b[ib[j]] * sb[j]
    for i in range(ka):
        ai = a[ia[i]] * sa[i]
        if ai == 0.0:
            continue
        base = oa[i]
        for j in range(kb):
            out[base + ob[j]] += ai * bs[j]
    s = 0.0
    for o in range(out.size):
        out[o] *= uo[o]
        s += out[o]
    z = s * bint
    if normalise and z > 0.0 and math.isfinite(z):
        for o in range(out.size):
            out[o] /= z
    return z


def product(domain: str, a: np.ndarray, b: np.ndarray, normalise: bool) -> tuple[np.ndarray, float]:
    """``(coefficients of the product (read-only), its integral z)`` of two C-contiguous read-only coefficient
    arrays of the same domain layout, divided by z when ``normalise`` (and z is positive and finite)."""
    plan = product_plan(domain, a.shape, b.shape)
    if plan.big:  # degrees beyond the scaled convolution's float range: the reference shift-add
        out = bernstein_product(a, b, domain)
        z = float(out.sum()) * plan.bint
        if normalise and z > 0.0 and math.isfinite(z):
            out = out / z
    else:
        out = np.empty(plan.out_shape)
        z = product_kernel(a.ravel(), b.ravel(), plan.iplan, plan.fplan, out.ravel(), normalise)
    out.setflags(write=False)
    return out, z


# ---------------------------------------------------------------------------- moments
@functools.lru_cache(maxsize=256)
def simplex_plan(n: int, dim: int) -> tuple[np.ndarray, np.ndarray]:
    """``(idx (K,), alphas (K, dim))``: flat indices of the basis entries of degree n and their Dirichlet
    parameters ``alpha + 1`` (all N entries of the multi-index), in C order of the padded array."""
    shape = (n + 1,) * (dim - 1)
    flat = np.flatnonzero(valid_mask("simplex", shape).ravel())
    idx = np.stack(np.unravel_index(flat, shape), axis=1)
    full = np.concatenate([idx, n - idx.sum(1, keepdims=True)], axis=1) + 1.0
    return read_only(flat.astype(np.int64)), read_only(full)


@njit(cache=True)
def box_moments_kernel(c, shape, bint):
    """Mean (d,) and second-moment matrix (d, d) of a box density: coefficients ``c`` (S,) flat of
    ``shape`` (d,) int64, basis integral ``bint``; component k is a product of Beta(k_i+1, n_i-k_i+1)."""
    d = shape.size
    mean = np.zeros(d)
    m2 = np.zeros((d, d))
    k = np.zeros(d, dtype=np.int64)
    mu = np.empty(d)
    for f in range(c.size):
        w = c[f] * bint
        for i in range(d):
            mu[i] = (k[i] + 1.0) / (shape[i] + 1.0)
        for i in range(d):
            mean[i] += w * mu[i]
            m2[i, i] += w * ((k[i] + 1.0) * (k[i] + 2.0) / ((shape[i] + 1.0) * (shape[i] + 2.0)))
            for j in range(i + 1, d):
                m2[i, j] += w * (mu[i] * mu[j])
        ax = d - 1  # next multi-index, C order
        while ax >= 0:
            k[ax] += 1
            if k[ax] < shape[ax]:
                break
            k[ax] = 0
            ax -= 1
    for i in range(d):
        for j in range(i + 1, d):
            m2[j, i] = m2[i, j]
    return mean, m2


@njit(cache=True)
def simplex_moments_kernel(c, idx, alphas, bint):
    """Mean (N,) and second-moment matrix (N, N) of a simplex density: flat coefficients ``c``, basis entries
    ``idx`` (K,) with Dirichlet parameters ``alphas`` (K, N), basis integral ``bint``."""
    K, N = alphas.shape
    a0 = 0.0
    for i in range(N):
        a0 += alphas[0, i]
    s1 = np.zeros(N)
    s2 = np.zeros((N, N))
    for r in range(K):
        w = c[idx[r]] * bint
        for i in range(N):
            s1[i] += w * alphas[r, i]
            for j in range(i, N):
                s2[i, j] += w * alphas[r, i] * alphas[r, j]
    den = a0 * (a0 + 1.0)
    mean = s1 / a0
    m2 = np.empty((N, N))
    for i in range(N):
        for j in range(i, N):
            m2[i, j] = m2[j, i] = s2[i, j] / den
        m2[i, i] += s1[i] / den
    return mean, m2


def group_moments(p: BernsteinPoly) -> tuple[np.ndarray, np.ndarray]:
    """``(mean, second moments)`` of the normalised density ``p`` (box: its d variables; simplex: N)."""
    c = p.coeffs
    if p.domain == "box":
        return box_moments_kernel(c.ravel(), shape_array(c.shape), p.basis_integral())
    idx, alphas = simplex_plan(p.degree, p.dim)
    return simplex_moments_kernel(c.ravel(), idx, alphas, p.basis_integral())


# ---------------------------------------------------------------------------- mixture sampling
@njit(cache=True)
def _components(c, idx, rng, n):
    """n component indices (positions in ``idx``) drawn with probability proportional to ``c[idx]``: the
    cumulative weights searched with ``n`` uniforms drawn first (numpy's ``searchsorted(side='right')``)."""
    K = idx.size
    cw = np.empty(K)
    acc = 0.0
    for r in range(K):
        acc += c[idx[r]]
        cw[r] = acc
    u = np.empty(n)
    for i in range(n):
        u[i] = rng.random() * cw[K - 1]
    comp = np.empty(n, dtype=np.int64)
    for i in range(n):
        lo, hi = 0, K
        while lo < hi:  # first r with cw[r] > u
            mid = (lo + hi) // 2
            if cw[mid] <= u[i]:
                lo = mid + 1
            else:
                hi = mid
        comp[i] = min(lo, K - 1)
    return comp


@njit(cache=True)
def mixture_box_kernel(c, shape, rng, n, a_off, b_off):
    """n exact draws (n, d) from a box density with non-negative flat coefficients ``c`` of ``shape`` (d,):
    component k by weight, then ``theta_i ~ Beta(k_i + a_off, n_i - k_i + b_off)`` (``a_off = b_off = 1``;
    other offsets exist for the tests' perturbed control).  Same stream as the numpy reference draws."""
    d = shape.size
    comp = _components(c, np.arange(c.size), rng, n)
    out = np.empty((n, d))
    k = np.empty(d, dtype=np.int64)
    for i in range(n):
        f = comp[i]
        for ax in range(d - 1, -1, -1):
            k[ax] = f % shape[ax]
            f //= shape[ax]
        for ax in range(d):
            out[i, ax] = rng.beta(k[ax] + a_off, shape[ax] - 1 - k[ax] + b_off)
    return out


@njit(cache=True)
def mixture_simplex_kernel(c, idx, alphas, rng, n):
    """n exact draws (n, N) from a simplex density with non-negative flat coefficients ``c``: component r of the
    basis entries ``idx`` (K,) by weight, then ``Dirichlet(alphas[r])`` (alphas (K, N)) by normalised gammas."""
    N = alphas.shape[1]
    comp = _components(c, idx, rng, n)
    out = np.empty((n, N))
    for i in range(n):
        s = 0.0
        for j in range(N):
            g = rng.standard_gamma(alphas[comp[i], j])
            out[i, j] = g
            s += g
        for j in range(N):
            out[i, j] /= s
    return out


def mixture_draw(p: BernsteinPoly, rng: np.random.Generator, n: int) -> np.ndarray:
    """Compiled ``bernstein_sampling.mixture_draw(p, rng, n)`` (non-negative coefficients): (n, dim) draws."""
    c = p.coeffs.ravel()
    if p.domain == "box":
        return mixture_box_kernel(c, shape_array(p.coeffs.shape), rng, int(n), 1.0, 1.0)
    idx, alphas = simplex_plan(p.degree, p.dim)
    return mixture_simplex_kernel(c, idx, alphas, rng, int(n))
