"""Compiled (numba) degree reductions of the exact Bernstein belief: the OLS projection and the NNLS one.

The reference is :func:`~hybridsa.beliefs.bernstein_ops.project_ols` / :func:`~hybridsa.beliefs.bernstein_ops.project_positive`
followed by the renormalisation in :meth:`PolynomialBelief.reduce_degree` (``backend="python"``).  The
projection matrices depend only on degrees: they come from the same functions of ``bernstein_ops`` (so
they are the reference's matrices bit for bit), cached per degree; the kernels apply them and solve the
NNLS problem with :func:`nnls_kernel`, a Lawson-Hanson active-set solver (Householder QR updated as columns
enter the passive set, Givens rotations as they leave), the algorithm of ``scipy.optimize.nnls``.
"""

from __future__ import annotations

import functools
import math

import numpy as np
from numba import njit

from hybridsa.beliefs.bernstein import BernsteinPoly
from hybridsa.beliefs.bernstein_kernels import basis_integral, read_only, simplex_plan
from hybridsa.beliefs.bernstein_ops import box_projection_1d, gram_root, log_binom, simplex_gram, simplex_projection


@njit(cache=True)
def apply_axis_kernel(c, pre, s, post, mat):
    """``out[p, i, q] = sum_k mat[i, k] c[p, k, q]``: ``c`` (pre*s*post,) flat, ``mat`` (t, s); out (pre*t*post,)."""
    t = mat.shape[0]
    out = np.zeros(pre * t * post)
    for p in range(pre):
        for i in range(t):
            o = (p * t + i) * post
            for k in range(s):
                m = mat[i, k]
                if m == 0.0:
                    continue
                src = (p * s + k) * post
                for q in range(post):
                    out[o + q] += m * c[src + q]
    return out


@njit(cache=True)
def nnls_kernel(A, b, maxiter):
    """Lawson-Hanson NNLS: ``argmin ||A x - b||_2`` subject to ``x >= 0``.

    Args:
        A: (m, n) matrix; b: (m,) right-hand side; maxiter: inner-loop iteration limit.

    Returns:
        ``(x (n,), rnorm, info)``: the solution, ``||A x - b||_2``, and 0 (solved) or 3 (``maxiter`` reached).
    """
    m, n = A.shape
    at = np.empty((n, m))  # at[j]: column j of A, transformed with b by the orthogonal updates
    for i in range(m):
        for j in range(n):
            at[j, i] = A[i, j]
    bb = b.copy()
    x = np.zeros(n)
    w = np.zeros(n)
    zz = np.empty(m)
    v = np.empty(m)
    index = np.arange(n)  # index[:nsetp]: the passive set P (in triangular order), index[nsetp:]: Z
    nsetp, it, info = 0, 0, 0
    done = False
    while nsetp < min(m, n) and not done:
        for k in range(nsetp, n):  # dual vector on Z (np.dot: BLAS, several times a scalar loop's speed)
            j = index[k]
            w[j] = np.dot(at[j, nsetp:], bb[nsetp:])
        # The Z column with the largest dual entry that is independent of P and gets a positive value.
        while True:
            wmax, iz = 0.0, -1
            for k in range(nsetp, n):
                if w[index[k]] > wmax:
                    wmax, iz = w[index[k]], k
            if iz < 0:  # KKT conditions hold
                done = True
                break
            j = index[iz]
            alpha = at[j, nsetp]
            xn = 0.0
            for r in range(nsetp + 1, m):
                xn += at[j, r] * at[j, r]
            norm = math.sqrt(alpha * alpha + xn)
            unorm = 0.0
            for r in range(nsetp):
                unorm += at[j, r] * at[j, r]
            unorm = math.sqrt(unorm)
            if norm > 0.0 and unorm + 0.01 * norm > unorm:  # the book's independence test (FACTOR = 0.01)
                beta = -norm if alpha >= 0.0 else norm  # Householder: H col = beta e_1, v = [1, col[1:] / v0]
                v0 = alpha - beta
                tau = (beta - alpha) / beta
                v[nsetp] = 1.0
                for r in range(nsetp + 1, m):
                    v[r] = at[j, r] / v0
                for r in range(m):  # (explicit loops: slice assignments cost compile time)
                    zz[r] = bb[r]
                acc = 0.0
                for r in range(nsetp, m):
                    acc += v[r] * zz[r]
                acc *= tau
                for r in range(nsetp, m):
                    zz[r] -= acc * v[r]
                if zz[nsetp] / beta > 0.0:
                    break
            w[j] = 0.0  # rejected: look at the next dual entry
        if done:
            break
        # Move j from Z to P: transform b and the other Z columns, store the new triangular column.
        for r in range(m):
            bb[r] = zz[r]
        index[iz] = index[nsetp]
        index[nsetp] = j
        for k in range(nsetp + 1, n):
            jj = index[k]
            acc = tau * np.dot(v[nsetp:], at[jj, nsetp:])
            for r in range(nsetp, m):
                at[jj, r] -= acc * v[r]
        at[j, nsetp] = beta
        for r in range(nsetp + 1, m):
            at[j, r] = 0.0
        nsetp += 1
        w[j] = 0.0
        _back_substitute(at, bb, index, nsetp, zz)
        while True:  # inner loop: step towards the unconstrained solution on P while it stays feasible
            it += 1
            if it > maxiter:
                info = 3
                done = True
                break
            step, jj = 2.0, -1
            for ip in range(nsetp):
                if zz[ip] <= 0.0:
                    l = index[ip]
                    t = -x[l] / (zz[ip] - x[l])
                    if step > t:
                        step, jj = t, ip
            if jj < 0:
                break
            for ip in range(nsetp):
                l = index[ip]
                x[l] += step * (zz[ip] - x[l])
            while jj >= 0:  # move index[jj] (and any other non-positive entry) from P to Z
                i = index[jj]
                x[i] = 0.0
                for p in range(jj + 1, nsetp):
                    ii = index[p]
                    index[p - 1] = ii
                    f, g = at[ii, p - 1], at[ii, p]
                    rad = math.hypot(f, g)  # Givens rotation zeroing at[ii, p]
                    cs, sn = 1.0, 0.0
                    if rad > 0.0:
                        cs, sn = f / rad, g / rad
                    at[ii, p - 1], at[ii, p] = rad, 0.0
                    for k in range(n):
                        if k != ii:
                            t1, t2 = at[k, p - 1], at[k, p]
                            at[k, p - 1] = cs * t1 + sn * t2
                            at[k, p] = -sn * t1 + cs * t2
                    t1, t2 = bb[p - 1], bb[p]
                    bb[p - 1] = cs * t1 + sn * t2
                    bb[p] = -sn * t1 + cs * t2
                nsetp -= 1
                index[nsetp] = i
                jj = -1
                for ip in range(nsetp):
                    if x[index[ip]] <= 0.0:
                        jj = ip
                        break
            _back_substitute(at, bb, index, nsetp, zz)
        if done:
            break
        for ip in range(nsetp):
            x[index[ip]] = zz[ip]
    rnorm = 0.0
    for r in range(nsetp, m):
        rnorm += bb[r] * bb[r]
    return x, math.sqrt(rnorm), info


@njit(cache=True)
def _back_substitute(at, bb, index, nsetp, zz):
    """``zz[:nsetp]`` solves the triangular system ``R z = bb[:nsetp]``, ``R[r, c] = at[index[c], r]``."""
    for r in range(bb.size):
        zz[r] = bb[r]
    for c in range(nsetp - 1, -1, -1):
        col = index[c]
        zz[c] /= at[col, c]
        for r in range(c):
            zz[r] -= at[col, r] * zz[c]


def nnls(A: np.ndarray, b: np.ndarray, maxiter: int | None = None) -> tuple[np.ndarray, float]:
    """``scipy.optimize.nnls(A, b, maxiter=...)`` compiled: ``(x, ||A x - b||)``; RuntimeError at ``maxiter``."""
    A = read_only(np.asarray(A, dtype=float))
    b = read_only(np.asarray(b, dtype=float).ravel())
    x, rnorm, info = nnls_kernel(A, b, int(maxiter or 3 * A.shape[1]))
    if info == 3:
        raise RuntimeError("Maximum number of iterations reached.")
    return x, rnorm


# ---------------------------------------------------------------------------- degree-only data, cached
@functools.lru_cache(maxsize=256)
def _ols_axis(t: int, s: int) -> np.ndarray:
    return read_only(box_projection_1d(t, s - 1))


@functools.lru_cache(maxsize=256)
def _positive_axis(t: int, s: int) -> tuple[np.ndarray, np.ndarray]:
    """``(R^{-T} H (t+1, s), R (t+1, t+1))`` of one box axis, the matrices of ``project_positive``."""
    i, k = np.arange(t + 1)[:, None], np.arange(s)[None, :]
    h = np.exp(log_binom(t, i) + log_binom(s - 1, k) - log_binom(t + s - 1, i + k)) / (t + s)
    g = np.exp(log_binom(t, i) + log_binom(t, i.T) - log_binom(2 * t, i + i.T)) / (2 * t + 1)
    root, inv_t = gram_root(g)
    return read_only(inv_t @ h), read_only(root)


@functools.lru_cache(maxsize=64)
def _positive_box_root(tgt: tuple[int, ...]) -> np.ndarray:
    return read_only(functools.reduce(np.kron, [_positive_axis(t, t + 1)[1] for t in tgt]))


@functools.lru_cache(maxsize=64)
def _positive_simplex(m: int, n: int, dim: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    root, inv_t = gram_root(simplex_gram(m, m, dim))
    return read_only(root), read_only(inv_t), read_only(simplex_gram(m, n, dim))


def _apply_axes(c: np.ndarray, mats) -> tuple[np.ndarray, tuple[int, ...]]:
    """Apply ``mats[ax]`` (None: identity) along every axis of ``c``; ``(flat result, shape)``."""
    shape, flat = list(c.shape), c.ravel()
    for ax, mat in enumerate(mats):
        if mat is None:
            continue
        pre, post = math.prod(shape[:ax]), math.prod(shape[ax + 1 :])
        flat = apply_axis_kernel(flat, pre, shape[ax], post, mat)
        flat.setflags(write=False)
        shape[ax] = mat.shape[0]
    return flat, tuple(shape)


def _normalised(flat: np.ndarray, domain: str, dim: int, shape: tuple[int, ...]) -> BernsteinPoly:
    z = float(flat.sum()) * basis_integral(domain, shape)
    if not (z > 0.0 and math.isfinite(z)):
        raise ValueError(f"the reduced density has integral {z!r}; it cannot be normalised")
    return BernsteinPoly._trusted((flat / z).reshape(shape), domain, dim)


def _simplex_dense(v: np.ndarray, m: int, dim: int) -> np.ndarray:
    idx, _ = simplex_plan(m, dim)
    out = np.zeros((m + 1) ** (dim - 1))
    out[idx] = v
    return out


def reduce_ols(p: BernsteinPoly, target) -> BernsteinPoly:
    """``project_ols(p, target)`` renormalised: target a per-axis tuple (box, each <= p's degree) or an int."""
    if p.domain == "box":
        mats = [_ols_axis(t, s) if t < s - 1 else None for t, s in zip(target, p.coeffs.shape)]
        flat, shape = _apply_axes(p.coeffs, mats)
        return _normalised(flat, "box", p.dim, shape)
    m, n = int(target), p.degree
    v = simplex_projection(m, n, p.dim) @ p.coeffs.ravel()[simplex_plan(n, p.dim)[0]]
    return _normalised(_simplex_dense(v, m, p.dim), "simplex", p.dim, (m + 1,) * (p.dim - 1))


def reduce_positive(p: BernsteinPoly, target) -> BernsteinPoly:
    """``project_positive(p, target)`` renormalised (the NNLS by :func:`nnls_kernel`); target as :func:`reduce_ols`."""
    if p.domain == "box":
        tgt = tuple(min(int(t), s - 1) for t, s in zip(target, p.coeffs.shape))
        hc, shape = _apply_axes(p.coeffs, [_positive_axis(t, s)[0] for t, s in zip(tgt, p.coeffs.shape)])
        r = _positive_box_root(tgt)
    else:
        m, n = int(target), p.degree
        r, inv_t, g_mn = _positive_simplex(m, n, p.dim)
        hc = inv_t @ (g_mn @ p.coeffs.ravel()[simplex_plan(n, p.dim)[0]])
        shape = (m + 1,) * (p.dim - 1)
    hc.setflags(write=False)
    x, _, info = nnls_kernel(r, hc, 50 * r.shape[1])
    if info == 3:
        raise RuntimeError("Maximum number of iterations reached.")
    if p.domain == "simplex":
        x = _simplex_dense(x, m, p.dim)
    return _normalised(x, p.domain, p.dim, shape)
