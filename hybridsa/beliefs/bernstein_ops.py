"""Operations on Bernstein polynomials: degree reduction, error measures, range certification.

* :func:`project_ols` — the seed's least-squares degree reduction (Ch.5 eq. 5.1-5.6), i.e. the L2
  projection onto polynomials of a lower degree, generalised to the N-box (per axis: the
  projection onto a tensor-product space is the tensor product of the 1-D projections) and to the
  simplex (the full Gram system).  It preserves the integral (constants lie in the target space)
  but may create negative coefficients.
* :func:`project_positive` — the L2-closest polynomial of the target degree with non-negative
  Bernstein coefficients (NNLS in the Cholesky factor of the Gram matrix), rescaled to the same
  integral.  It keeps a reduced belief a true Beta/Dirichlet mixture, so exact sampling survives.
* :func:`l2_distance`, :func:`kl_divergence` — the errors reported by a reduction.
* :func:`certify_range` — proves ``lo <= p <= hi`` on the domain with Bernstein coefficient bounds
  and de Casteljau subdivision (the simplex via collapsed coordinates), or finds a violating point.
* :func:`validate_transition_polys` — the HP^2-MDP well-formedness check (seed eq. 3).
"""

from __future__ import annotations

import functools
import logging
import math
from collections.abc import Hashable, Mapping

import numpy as np
from scipy.optimize import nnls
from scipy.special import gammaln

from hybridsa.beliefs.bernstein import BernsteinPoly, FactoredPoly, valid_mask
from hybridsa.types import ModelError

log = logging.getLogger(__name__)
_FLOAT_GRAM_MAX_DEGREE = 12  # Bernstein Gram cond ~ C(2m+1, m): 5e6 at m=12, fine in float64


# ---------------------------------------------------------------------------- Gram matrices
def log_binom(n, k):
    return gammaln(n + 1) - gammaln(k + 1) - gammaln(n - k + 1)


@functools.lru_cache(maxsize=256)
def box_projection_1d(m: int, n: int) -> np.ndarray:
    """P (m+1, n+1): Bernstein coefficients at degree m of the L2 projection of B_{k,n} on [0,1].

    ``P = G_m^{-1} H_{m,n}`` with ``G_m[i,j] = <B_{i,m}, B_{j,m}>`` and ``H[i,k] = <B_{i,m}, B_{k,n}>``
    (seed eq. 5.6, transposed to the Bernstein basis: ``Phi`` becomes these Gram matrices).
    """
    if m >= n:
        raise ValueError("projection target must be lower than the source degree")
    if m <= _FLOAT_GRAM_MAX_DEGREE:
        i, j, k = np.arange(m + 1)[:, None], np.arange(m + 1)[None, :], np.arange(n + 1)[None, :]
        g = np.exp(log_binom(m, i) + log_binom(m, j) - log_binom(2 * m, i + j)) / (2 * m + 1)
        h = np.exp(log_binom(m, i) + log_binom(n, k) - log_binom(m + n, i + k)) / (m + n + 1)
        return np.linalg.solve(g, h)
    import mpmath  # high degrees: the Gram matrix is too ill-conditioned for float64

    with mpmath.workdps(int(0.65 * m) + 30):
        b = mpmath.binomial
        g = mpmath.matrix(m + 1, m + 1)
        for i in range(m + 1):
            for j in range(m + 1):
                g[i, j] = b(m, i) * b(m, j) / b(2 * m, i + j) / (2 * m + 1)
        h = mpmath.matrix(m + 1, n + 1)
        for i in range(m + 1):
            for k in range(n + 1):
                h[i, k] = b(m, i) * b(n, k) / b(m + n, i + k) / (m + n + 1)
        p = mpmath.lu_solve(g, h)
        return np.array(p.tolist(), dtype=float)


def _simplex_indices(m: int, dim: int) -> np.ndarray:
    """Valid multi-indices (first N-1 entries) of degree m, shape (K, N-1), C-order of the grid."""
    return np.argwhere(valid_mask("simplex", (m + 1,) * (dim - 1)))


def simplex_gram(m: int, n: int, dim: int) -> np.ndarray:
    """<B^m_alpha, B^n_gamma> on the simplex over the valid multi-indices, shape (K_m, K_n)."""
    ia, ig = _simplex_indices(m, dim), _simplex_indices(n, dim)

    def logmult(deg, idx):
        full = np.concatenate([idx, deg - idx.sum(1, keepdims=True)], axis=1)
        return gammaln(deg + 1) - gammaln(full + 1).sum(1), full

    la, fa = logmult(m, ia)
    lg, fg = logmult(n, ig)
    fs = fa[:, None, :] + fg[None, :, :]
    lsum = gammaln(m + n + 1) - gammaln(fs + 1).sum(2)
    return np.exp(la[:, None] + lg[None, :] - lsum + gammaln(m + n + 1) - gammaln(m + n + dim))


@functools.lru_cache(maxsize=64)
def simplex_projection(m: int, n: int, dim: int) -> np.ndarray:
    if m > _FLOAT_GRAM_MAX_DEGREE + 2:
        log.warning("simplex OLS projection to degree %d in float64: Gram matrix is ill-conditioned", m)
    return np.linalg.solve(simplex_gram(m, m, dim), simplex_gram(m, n, dim))


def to_vec(poly: BernsteinPoly) -> np.ndarray:
    """The coefficients that are basis functions as a flat vector (simplex padding dropped)."""
    return poly.coeffs[poly.valid_mask()] if poly.domain == "simplex" else poly.coeffs.ravel()


def _from_vec(v: np.ndarray, domain: str, dim: int, shape: tuple[int, ...]) -> BernsteinPoly:
    if domain == "box":
        return BernsteinPoly(v.reshape(shape), domain, dim)
    c = np.zeros(shape)
    c[valid_mask("simplex", shape)] = v
    return BernsteinPoly(c, domain, dim)


# ---------------------------------------------------------------------------- reductions
def project_ols(poly: BernsteinPoly, degree) -> BernsteinPoly:
    """L2 (least-squares) projection onto polynomials of ``degree`` (seed Ch.5 eq. 5.6).

    Args:
        poly: the polynomial.
        degree: target; box: int or per-dim tuple (axes already at or below it are untouched,
            axes below it are elevated); simplex: int.

    Returns:
        the projected polynomial (same integral; coefficients may be negative).
    """
    target = poly._norm_degree(degree)
    if poly.domain == "box":
        c = poly.coeffs
        for ax, (t, s) in enumerate(zip(target, c.shape)):
            if t < s - 1:
                c = np.moveaxis(np.tensordot(box_projection_1d(t, s - 1), c, axes=([1], [ax])), 0, ax)
        out = BernsteinPoly(c, "box", poly.dim)
        return out.elevate(tuple(max(t, d) for t, d in zip(target, out.degree)))
    m, n = target[0], poly.degree
    if m >= n:
        return poly.elevate(m)
    v = simplex_projection(m, n, poly.dim) @ to_vec(poly)
    return _from_vec(v, "simplex", poly.dim, (m + 1,) * (poly.dim - 1))


def gram_root(g: np.ndarray, rcond: float = 1e-14) -> tuple[np.ndarray, np.ndarray]:
    """``(R, R^{-T})`` with ``R^T R = G`` from ``G = V diag(l) V^T``; tiny eigenvalues are dropped."""
    lam, vec = np.linalg.eigh(g)
    keep = lam > rcond * lam.max()
    root = np.sqrt(np.where(keep, lam, 0.0))
    inv = np.where(keep, 1.0 / np.where(keep, root, 1.0), 0.0)
    return root[:, None] * vec.T, inv[:, None] * vec.T


def project_positive(poly: BernsteinPoly, degree) -> BernsteinPoly:
    """The L2-closest polynomial of ``degree`` with non-negative Bernstein coefficients.

    Solves ``min ||p - q||_{L2}`` over ``q = sum c_b B_b, c >= 0`` as NNLS in a square root ``R``
    of the Gram matrix (``||p - q||^2 = ||R c - R^{-T} H c_p||^2 + const``), then rescales to
    the integral of ``p``.  Box Gram matrices are Kronecker products of 1-D ones.  The root comes
    from an eigendecomposition rather than Cholesky: Bernstein Gram matrices lose positive
    definiteness in float64 near degree 20 (condition ~4^n), and directions with eigenvalues
    below 1e-14 of the largest carry no L2 weight, so they are dropped (a pseudo-inverse).
    """
    target = poly._norm_degree(degree)
    cur = tuple(s - 1 for s in poly.coeffs.shape)
    if all(t >= c for t, c in zip(target, cur)) and poly.min_coeff() >= 0:
        return poly.elevate(target if poly.domain == "box" else target[0])
    if poly.domain == "box":
        tgt = tuple(min(t, c) for t, c in zip(target, cur))
        rs, hc = [], poly.coeffs
        for ax, (t, s) in enumerate(zip(tgt, hc.shape)):
            i, k = np.arange(t + 1)[:, None], np.arange(s)[None, :]
            h = np.exp(log_binom(t, i) + log_binom(s - 1, k) - log_binom(t + s - 1, i + k)) / (t + s)
            g = np.exp(log_binom(t, i) + log_binom(t, i.T) - log_binom(2 * t, i + i.T)) / (2 * t + 1)
            root, inv_t = gram_root(g)
            hc = np.moveaxis(np.tensordot(inv_t @ h, hc, axes=([1], [ax])), 0, ax)
            rs.append(root)
        r = functools.reduce(np.kron, rs)
        shape = tuple(t + 1 for t in tgt)
    else:
        m, n = target[0], poly.degree
        r, inv_t = gram_root(simplex_gram(m, m, poly.dim))
        hc = inv_t @ (simplex_gram(m, n, poly.dim) @ to_vec(poly))
        shape = (m + 1,) * (poly.dim - 1)
    x, _ = nnls(r, np.ravel(hc), maxiter=50 * r.shape[1])
    q = _from_vec(x, poly.domain, poly.dim, shape)
    if poly.domain == "box":
        q = q.elevate(tuple(max(t, d) for t, d in zip(target, q.degree)))
    iq = q.integral()
    return q * (poly.integral() / iq) if iq > 0 else q


# ---------------------------------------------------------------------------- error measures
def l2_distance(p: BernsteinPoly, q: BernsteinPoly) -> float:
    """Exact ``||p - q||_{L2(domain)}`` (closed form via the product and the integral)."""
    d = p - q
    return math.sqrt(max((d * d).integral(), 0.0))


def quadrature(domain: str, dim: int, degree_hint: int, max_points: int = 200_000):
    """Gauss-Legendre nodes/weights on the box or (collapsed coordinates) the simplex.

    Returns:
        ``(theta (M, dim), weights (M,))``; the simplex nodes carry all ``dim`` components.
    """
    nax = dim if domain == "box" else dim - 1
    # At least 16 nodes per axis, unless that would break max_points (16^5 > 200k already).
    per = int(min(max(16, 2 * degree_hint + 16), max_points ** (1.0 / nax) + 1e-9))
    per = max(per, 2)
    x, w = np.polynomial.legendre.leggauss(per)
    x, w = 0.5 * (x + 1.0), 0.5 * w
    grids = np.meshgrid(*([x] * nax), indexing="ij")
    u = np.stack([g.ravel() for g in grids], axis=1)
    wt = functools.reduce(np.multiply.outer, [w] * nax).ravel()
    if domain == "box":
        return u, wt
    th, rest, jac = np.zeros((len(u), dim)), np.ones(len(u)), np.ones(len(u))
    for i in range(dim - 1):
        th[:, i] = rest * u[:, i]
        jac *= rest
        rest = rest * (1.0 - u[:, i])
    th[:, -1] = rest
    # Jacobian of (u_1..u_{N-1}) -> (theta_1..theta_{N-1}) is prod_i rest_i (rest before step i).
    return th, wt * jac


def kl_divergence(p: BernsteinPoly, q: BernsteinPoly, floor: float = 1e-300) -> tuple[float, float]:
    """``KL(p || q+)`` by quadrature, where ``q+ = max(q, 0)`` renormalised.

    ``q+`` is what a sampler of a signed ``q`` actually draws from (MCMC targets ``max(q,0)``).
    Where ``q+`` is 0 but ``p`` is not, ``q`` is floored at ``floor`` so the value is finite but
    large (the report's ``negative_mass`` says how much mass was cut).

    Returns:
        ``(kl, negative_mass)`` with ``negative_mass = int max(-q, 0) / int |q|``.
    """
    hint = max(np.max(p.degree), np.max(q.degree))
    th, w = quadrature(p.domain, p.dim, int(hint))
    pv, qv = np.maximum(p(th), 0.0), q(th)
    zp = float(w @ pv)
    qp = np.maximum(qv, 0.0)
    zq, zneg = float(w @ qp), float(w @ np.maximum(-qv, 0.0))
    pn, qn = pv / zp, np.maximum(qp / max(zq, floor), floor)
    mask = pn > 0
    kl = float(np.sum(w[mask] * pn[mask] * (np.log(pn[mask]) - np.log(qn[mask]))))
    return max(kl, 0.0), zneg / max(zq + zneg, floor)


# ---------------------------------------------------------------------------- range certification
def _split_half(c: np.ndarray, ax: int) -> tuple[np.ndarray, np.ndarray]:
    """de Casteljau subdivision at 1/2 along ``ax``: coefficients of both halves."""
    c = np.moveaxis(c, ax, 0)
    left, right, tri = [c[0]], [c[-1]], c
    for _ in range(c.shape[0] - 1):
        tri = 0.5 * (tri[:-1] + tri[1:])
        left.append(tri[0])
        right.append(tri[-1])
    return np.moveaxis(np.stack(left), 0, ax), np.moveaxis(np.stack(right[::-1]), 0, ax)


def simplex_to_box(poly: BernsteinPoly) -> BernsteinPoly:
    """``p o phi`` on ``[0,1]^(N-1)`` with the collapsed map ``theta_i = u_i prod_{j<i}(1-u_j)``.

    ``B^n_alpha(phi(u)) = prod_i B_{alpha_i, n - sum_{j<i} alpha_j}(u_i)``, each factor elevated to
    degree n, so the box coefficients are non-negative combinations of the simplex ones and the
    range of ``p`` on the simplex is the range of the result on the box.
    """
    n, nax = poly.degree, poly.dim - 1
    out = np.zeros((n + 1,) * nax)

    def elev_row(m, k):
        l = np.arange(n + 1)
        ok = (l >= k) & (l - k <= n - m)
        r = np.zeros(n + 1)
        r[ok] = np.exp(log_binom(m, k) + log_binom(n - m, l[ok] - k) - log_binom(n, l[ok]))
        return r

    for alpha, cval in poly.terms():
        if cval == 0.0:
            continue
        rows, used = [], 0
        for i in range(nax):
            rows.append(elev_row(n - used, alpha[i]))
            used += alpha[i]
        out += cval * functools.reduce(np.multiply.outer, rows)
    return BernsteinPoly(out, "box", nax)


def _phi(u: np.ndarray) -> np.ndarray:
    th, rest = [], 1.0
    for ui in u:
        th.append(rest * ui)
        rest *= 1.0 - ui
    return np.array(th + [rest])


def certify_range(
    poly: BernsteinPoly, lo: float, hi: float, tol: float = 1e-9, max_pieces: int = 20_000
) -> tuple[bool, float, np.ndarray | None]:
    """Prove ``lo - tol <= p <= hi + tol`` on the domain, or find where it fails.

    Bernstein coefficients bound the polynomial on each piece and corner coefficients are exact
    values, so a piece is either certified, refuted at a corner, or subdivided (de Casteljau).

    Returns:
        ``(ok, amount, point)``: ``amount`` is how far outside ``[lo, hi]`` the polynomial goes
        (exact at ``point`` when refuted; the coefficient bound when inconclusive, ``point=None``).
    """
    box = simplex_to_box(poly) if poly.domain == "simplex" else poly
    nax = box.coeffs.ndim
    stack = [(box.coeffs, np.zeros(nax), np.ones(nax), 0)]
    pieces, worst = 0, 0.0
    while stack:
        c, corner, width, depth = stack.pop()
        cmin, cmax = c.min(), c.max()
        if cmin >= lo - tol and cmax <= hi + tol:
            continue
        for idx in np.ndindex(*(2,) * nax):
            v = c[tuple(-1 if b else 0 for b in idx)]
            if v < lo - tol or v > hi + tol:
                u = corner + width * np.array(idx, dtype=float)
                pt = _phi(u) if poly.domain == "simplex" else u
                return False, float(max(lo - v, v - hi)), pt
        pieces += 1
        if pieces > max_pieces:
            return False, float(max(lo - cmin, cmax - hi, worst)), None
        worst = max(worst, lo - cmin, cmax - hi)
        degs = [s - 1 for s in c.shape]
        ax = int(np.argmax([d * w for d, w in zip(degs, width)]))
        left, right = _split_half(c, ax)
        w2 = width.copy()
        w2[ax] *= 0.5
        c2 = corner.copy()
        c2[ax] += w2[ax]
        stack.append((right, c2, w2, depth + 1))
        stack.append((left, corner.copy(), w2, depth + 1))
    return True, 0.0, None


def _dense(poly) -> BernsteinPoly:
    if isinstance(poly, FactoredPoly):
        return poly.to_dense()
    if isinstance(poly, BernsteinPoly):
        return poly
    raise ModelError(f"transition probability must be a BernsteinPoly or FactoredPoly, got {type(poly).__name__}")


def validate_transition_polys(
    rows: Mapping[tuple[Hashable, int], Mapping[Hashable, object]], tol: float = 1e-9
) -> None:
    """Check HP^2-MDP well-formedness (seed eq. 3) of every transition row.

    For each ``(s, a)``: the outcome polynomials sum to 1 identically (Bernstein coefficients of
    the sum at a common degree all equal 1) and each lies in ``[0, 1]`` on the domain (certified
    by :func:`certify_range`).

    Args:
        rows: ``{(s, a): {s2: BernsteinPoly | FactoredPoly}}``.
        tol: absolute tolerance on coefficients / values.

    Raises:
        ModelError: naming ``(s, a)`` (and ``s2``) and by how much the row fails.
    """
    for key, outs in rows.items():
        if not outs:
            raise ModelError(f"transition row {key!r} has no outcomes")
        polys = {s2: _dense(p) for s2, p in outs.items()}
        first = next(iter(polys.values()))
        for s2, p in polys.items():
            if (p.domain, p.dim) != (first.domain, first.dim):
                raise ModelError(
                    f"row {key!r}: outcome {s2!r} lives on {p.domain}/{p.dim}, others on {first.domain}/{first.dim}"
                )
        total = BernsteinPoly.constant(0.0, first.domain, first.dim)
        for p in polys.values():
            total = total + p
        dev = total - 1.0
        mask = dev.valid_mask()
        err = float(np.abs(dev.coeffs[mask]).max())
        if err > tol:
            th, _ = quadrature(first.domain, first.dim, 2, max_points=4096)
            vals = np.abs(dev(th))
            i = int(np.argmax(vals))
            raise ModelError(
                f"transition row {key!r}: outcome probabilities do not sum to 1; max |sum - 1| "
                f"over Bernstein coefficients is {err:.3g} (|sum - 1| = {vals[i]:.3g} at "
                f"theta={np.round(th[i], 4).tolist()})"
            )
        for s2, p in polys.items():
            ok, amount, pt = certify_range(p, 0.0, 1.0, tol)
            if not ok:
                where = f"at theta={np.round(pt, 6).tolist()}" if pt is not None else "(Bernstein bound, inconclusive)"
                raise ModelError(
                    f"transition row {key!r}, outcome {s2!r}: probability leaves [0, 1] by {amount:.3g} {where}"
                )
