"""Polynomials in the Bernstein basis on the box [0,1]^N and on the standard simplex.

The seed (Ch.5) writes beliefs and transition probabilities as monomial sums
``sum_j beta_j prod_i theta_i^{a_ij}``.  Products of such sums cancel catastrophically after a few
tens of updates, so every polynomial here is stored in the Bernstein basis (docs/design.md, "Polynomial
beliefs"):

* **box**, ``dim = N``: ``p(theta) = sum_k c_k prod_i B_{k_i, n_i}(theta_i)`` with
  ``B_{k,n}(t) = C(n,k) t^k (1-t)^(n-k)``; ``coeffs`` has shape ``(n_1+1, ..., n_N+1)``.
* **simplex**, ``dim = N`` components (``theta_N = 1 - sum_{i<N} theta_i``):
  ``p(theta) = sum_{|alpha|=n} c_alpha (n! / prod alpha_i!) prod_i theta_i^alpha_i``.  The
  coefficients are kept in a dense ``(n+1,)*(N-1)`` array indexed by ``alpha_1..alpha_{N-1}``;
  ``alpha_N = n - sum`` is implied and entries with ``sum > n`` are zero.  Integrals on the
  simplex are over ``theta_1..theta_{N-1}`` (Lebesgue), as in seed eq. 7.

With this layout the product of two polynomials is one convolution of binomially scaled
coefficients on both domains, and the integral of every basis function is the same constant
(``prod 1/(n_i+1)`` on the box, ``n!/(n+N-1)!`` on the simplex), so a density with non-negative
coefficients is a mixture of Beta products / Dirichlets with weights ``c * const``.

:class:`FactoredPoly` is a product of box polynomials over disjoint variable subsets; a factored
belief keeps it factored.  Degree reduction (L2 projection) and range certification (de Casteljau
subdivision) live in :mod:`hybridsa.beliefs.bernstein_ops`.
"""

from __future__ import annotations

import functools
import itertools
import math
from collections.abc import Iterable, Mapping, Sequence

import numpy as np
from scipy.signal import convolve
from scipy.special import gammaln, xlog1py, xlogy

DOMAINS = ("box", "simplex")
# Above this log-magnitude the scaled (binomial * coefficient) convolution could overflow float64,
# so the product switches to the hypergeometric-weight shift-add, which never forms binomials.
MAX_LOG_SCALE = 600.0
_EVAL_CHUNK = 2_000_000  # max elements of the (points x basis) work array per chunk


def _check_domain(domain: str, dim: int) -> None:
    if domain not in DOMAINS:
        raise ValueError(f"domain must be one of {DOMAINS}, got {domain!r}")
    if domain == "box" and dim < 1:
        raise ValueError(f"a box needs dim >= 1, got {dim}")
    if domain == "simplex" and dim < 2:
        raise ValueError(f"a simplex needs dim >= 2 components, got {dim}")


@functools.lru_cache(maxsize=256)
def log_scale(domain: str, shape: tuple[int, ...]) -> np.ndarray:
    """log of the basis normalisers: sum_i log C(n_i, k_i) (box) or log multinomial (simplex).

    Invalid simplex entries (sum of indices > n) are -inf.  Returned array is read-only.
    """
    if domain == "box":
        out = np.zeros(shape)
        for ax, s in enumerate(shape):
            n, k = s - 1, np.arange(s)
            lc = gammaln(n + 1) - gammaln(k + 1) - gammaln(n - k + 1)
            out = out + lc.reshape([-1 if a == ax else 1 for a in range(len(shape))])
    else:
        n = shape[0] - 1
        tot = _index_sum(shape)
        out = gammaln(n + 1) - gammaln(np.maximum(n - tot, 0) + 1)
        for ax, s in enumerate(shape):
            k = np.arange(s)
            out = out - gammaln(k + 1).reshape([-1 if a == ax else 1 for a in range(len(shape))])
        out = np.where(tot <= n, out, -np.inf)
    out.setflags(write=False)
    return out


@functools.lru_cache(maxsize=256)
def _index_sum(shape: tuple[int, ...]) -> np.ndarray:
    """Sum of the multi-index over a dense grid of ``shape`` (int array)."""
    out = sum(np.arange(s).reshape([-1 if a == ax else 1 for a in range(len(shape))]) for ax, s in enumerate(shape))
    out = np.broadcast_to(out, shape).copy()
    out.setflags(write=False)
    return out


def valid_mask(domain: str, shape: tuple[int, ...]) -> np.ndarray:
    """Which entries of a coefficient array of ``shape`` are basis functions: all on the box, the
    multi-indices with ``sum(k) <= n`` on the simplex (the rest of the dense array is padding)."""
    if domain == "box":
        return np.ones(shape, dtype=bool)
    return _index_sum(shape) <= shape[0] - 1


class BernsteinPoly:
    """An immutable polynomial in the Bernstein basis on the box or the simplex.

    Args:
        coeffs: Bernstein coefficients; box: shape ``(n_1+1, ..., n_N+1)``; simplex: shape
            ``(n+1,)*(N-1)`` indexed by ``alpha_1..alpha_{N-1}`` (entries with index sum > n must
            be zero; they are zeroed).
        domain: ``'box'`` or ``'simplex'``.
        dim: number of parameters N (box) / components N (simplex); inferred when omitted.
    """

    __slots__ = ("_c", "dim", "domain")
    __array_priority__ = 100  # make ndarray * poly defer to __rmul__

    def __init__(self, coeffs, domain: str = "box", dim: int | None = None):
        c = np.array(coeffs, dtype=float, copy=True)
        if dim is None:
            dim = c.ndim if domain == "box" else c.ndim + 1
        _check_domain(domain, dim)
        if domain == "box" and c.ndim != dim:
            raise ValueError(f"box dim {dim} needs a {dim}-D coefficient tensor, got shape {c.shape}")
        if domain == "simplex":
            if c.ndim != dim - 1 or len(set(c.shape)) > 1:
                raise ValueError(
                    f"simplex with {dim} components needs a cubic ({dim - 1})-D coefficient array, got shape {c.shape}"
                )
            c = np.where(valid_mask(domain, c.shape), c, 0.0)
        if not np.all(np.isfinite(c)):
            raise ValueError("Bernstein coefficients must be finite")
        c.setflags(write=False)
        self._c, self.domain, self.dim = c, domain, int(dim)

    @classmethod
    def _trusted(cls, coeffs: np.ndarray, domain: str, dim: int) -> BernsteinPoly:
        """Wrap a kernel's output without copying or validating (``backend="compiled"``).

        ``coeffs`` must be a fresh float64 C-contiguous array of this domain's layout, finite, with zero
        simplex padding, referenced nowhere else (it is made read-only here).
        """
        coeffs.setflags(write=False)
        p = object.__new__(cls)
        p._c, p.domain, p.dim = coeffs, domain, dim
        return p

    # ------------------------------------------------------------------ constructors
    @classmethod
    def constant(cls, c: float, domain: str, dim: int) -> BernsteinPoly:
        """The constant polynomial ``c`` (degree 0)."""
        _check_domain(domain, dim)
        nax = dim if domain == "box" else dim - 1
        return cls(np.full((1,) * nax, float(c)), domain, dim)

    @classmethod
    def linear(cls, c0: float, coeffs: Sequence[float], domain: str = "box") -> BernsteinPoly:
        """``c0 + sum_i coeffs[i] * theta_i`` (dim = len(coeffs)).

        Box: degree 1 in every variable (2^N coefficients ``c0 + sum_i coeffs[i] k_i``).
        Simplex: total degree 1, coefficient ``c0 + coeffs[i]`` at vertex i (``c0 = c0 sum theta``).
        """
        a = np.asarray(coeffs, dtype=float)
        dim = a.size
        _check_domain(domain, dim)
        if domain == "box":
            grid = np.indices((2,) * dim).reshape(dim, -1).T  # (2^N, N)
            return cls((c0 + grid @ a).reshape((2,) * dim), domain, dim)
        c = np.zeros((2,) * (dim - 1))
        for i in range(dim):
            idx = tuple(1 if j == i else 0 for j in range(dim - 1))
            c[idx] = c0 + a[i]
        return cls(c, domain, dim)

    @classmethod
    def from_monomials(
        cls, terms: Mapping[tuple[int, ...], float], domain: str, dim: int, degree: int | Sequence[int] | None = None
    ) -> BernsteinPoly:
        """Build from the seed's monomial form ``sum_j beta_j prod_i theta_i^{a_ij}``.

        Args:
            terms: exponent tuple (length ``dim``) -> coefficient.
            domain: ``'box'`` or ``'simplex'``.
            dim: N.
            degree: optional target degree (per-dim tuple or int for the box, int for the simplex);
                default the smallest that holds every term.

        Returns:
            the same polynomial in the Bernstein basis.
        """
        _check_domain(domain, dim)
        terms = {tuple(int(e) for e in k): float(v) for k, v in terms.items()}
        for k in terms:
            if len(k) != dim or min(k, default=0) < 0:
                raise ValueError(f"exponent tuple {k} must have {dim} non-negative entries")
        if domain == "box":
            deg = tuple(max([k[i] for k in terms] + [0]) for i in range(dim))
            a = np.zeros(tuple(d + 1 for d in deg))
            for k, v in terms.items():
                a[k] += v
            c = a
            for ax, n in enumerate(deg):
                c = np.moveaxis(np.tensordot(_mono_to_bern(n), c, axes=([1], [ax])), 0, ax)
            p = cls(c, domain, dim)
        else:
            # theta^a with |a| = m is prod(a_i!)/m! * B^m_a; bring every total degree to the max.
            bydeg: dict[int, np.ndarray] = {}
            n = max([sum(k) for k in terms] + [0])
            for k, v in terms.items():
                m = sum(k)
                arr = bydeg.setdefault(m, np.zeros((m + 1,) * (dim - 1)))
                arr[k[:-1]] += v * math.exp(sum(gammaln(e + 1) for e in k) - gammaln(m + 1))
            p = cls.constant(0.0, domain, dim).elevate(n)
            for m, arr in bydeg.items():
                p = p + cls(arr, domain, dim).elevate(n)
        return p.elevate(degree) if degree is not None else p

    # ------------------------------------------------------------------ basic properties
    @property
    def coeffs(self) -> np.ndarray:
        """The (read-only) Bernstein coefficient array (layout: see the class docstring)."""
        return self._c

    @property
    def degree(self) -> tuple[int, ...] | int:
        """Box: tuple of per-variable degrees ``(n_1..n_N)``; simplex: the total degree ``n``."""
        if self.domain == "box":
            return tuple(s - 1 for s in self._c.shape)
        return self._c.shape[0] - 1 if self._c.ndim else 0

    def _norm_degree(self, degree) -> tuple[int, ...]:
        """Target degree as an axis-shape tuple (minus one) for this domain."""
        if self.domain == "box":
            d = (int(degree),) * self.dim if np.isscalar(degree) else tuple(int(x) for x in degree)
            if len(d) != self.dim:
                raise ValueError(f"box degree needs {self.dim} entries, got {degree!r}")
            return d
        if not np.isscalar(degree):
            raise ValueError(f"a simplex degree is one int, got {degree!r}")
        return (int(degree),) * (self.dim - 1)

    def valid_mask(self) -> np.ndarray:
        """Boolean mask of the coefficient entries that are real basis functions."""
        return valid_mask(self.domain, self._c.shape)

    def basis_integral(self) -> float:
        """The integral of every basis function of this degree over the domain."""
        if self.domain == "box":
            return float(np.prod([1.0 / s for s in self._c.shape]))
        n = self.degree
        return math.exp(gammaln(n + 1) - gammaln(n + self.dim))

    def integral(self) -> float:
        """Closed-form integral over the domain (seed eq. 5 / eq. 8, in Bernstein form)."""
        return float(self._c.sum()) * self.basis_integral()

    def weights(self) -> np.ndarray:
        """Mixture weights ``c * basis_integral`` (sum to the integral); same layout as coeffs."""
        return self._c * self.basis_integral()

    def min_coeff(self) -> float:
        """Smallest Bernstein coefficient (>= 0 implies the polynomial is >= 0 on the domain)."""
        return float(self._c[self.valid_mask()].min())

    def max_coeff(self) -> float:
        """Largest Bernstein coefficient (an upper bound of the polynomial on the domain)."""
        return float(self._c[self.valid_mask()].max())

    def terms(self) -> Iterable[tuple[tuple[int, ...], float]]:
        """Yield ``(multi-index, coefficient)``; simplex multi-indices have all N entries."""
        n = self.degree
        for idx in zip(*np.nonzero(self.valid_mask())):
            idx = tuple(int(i) for i in idx)
            full = idx if self.domain == "box" else idx + (n - sum(idx),)
            yield full, float(self._c[idx])

    # ------------------------------------------------------------------ evaluation
    def __call__(self, theta) -> np.ndarray | float:
        """Evaluate at points of the domain.

        Args:
            theta: shape ``(N,)`` or ``(M, N)`` (simplex points carry all N components).

        Returns:
            a float for one point, else shape ``(M,)``.
        """
        th = np.asarray(theta, dtype=float)
        single = th.ndim == 1
        th = np.atleast_2d(th)
        if th.shape[1] != self.dim:
            raise ValueError(f"theta needs {self.dim} columns, got shape {np.shape(theta)}")
        th = np.clip(th, 0.0, 1.0)  # round-off just outside the domain would give NaN logs
        size = max(1, self._c.size)
        step = max(1, _EVAL_CHUNK // size)
        out = np.concatenate([self._eval(th[i : i + step]) for i in range(0, len(th), step)])
        return float(out[0]) if single else out

    def _eval(self, th: np.ndarray) -> np.ndarray:
        c = self._c
        if self.domain == "box":
            res = None
            for ax, s in enumerate(c.shape):
                b = _box_basis(s - 1, th[:, ax])  # (M, s)
                res = np.tensordot(b, c, axes=([1], [0])) if res is None else np.einsum("mk,mk...->m...", b, res)
            return res
        n, shape = self.degree, c.shape
        if c.ndim == 0:
            return np.full(len(th), float(c))
        tot = _index_sum(shape)
        logb = np.zeros((len(th),) + shape)
        for ax, s in enumerate(shape):
            k = np.arange(s)
            term = xlogy(k[None, :], th[:, ax : ax + 1])
            logb = logb + term.reshape((len(th),) + tuple(-1 if a == ax else 1 for a in range(len(shape))))
        rest = np.maximum(n - tot, 0)
        logb = logb + xlogy(rest[None], th[:, -1].reshape((-1,) + (1,) * len(shape)))
        logb = logb + log_scale("simplex", shape)[None]
        b = np.exp(logb)  # -inf (invalid entries) -> 0
        return np.tensordot(b, c, axes=(list(range(1, c.ndim + 1)), list(range(c.ndim))))

    # ------------------------------------------------------------------ arithmetic
    def _coerce(self, other) -> BernsteinPoly:
        if isinstance(other, BernsteinPoly):
            if other.domain != self.domain or other.dim != self.dim:
                raise ValueError(f"domain mismatch: {self.domain}/{self.dim} vs {other.domain}/{other.dim}")
            return other
        if np.isscalar(other):
            return BernsteinPoly.constant(float(other), self.domain, self.dim)
        return NotImplemented

    def common_degree(self, other: BernsteinPoly) -> tuple[BernsteinPoly, BernsteinPoly]:
        """Both elevated to the per-axis maximum of their degrees."""
        shape = tuple(max(a, b) for a, b in zip(self._c.shape, other._c.shape))
        deg = tuple(s - 1 for s in shape)
        d = deg if self.domain == "box" else (deg[0] if deg else max(self.degree, other.degree))
        return self.elevate(d), other.elevate(d)

    def __add__(self, other):
        other = self._coerce(other)
        if other is NotImplemented:
            return other
        a, b = self.common_degree(other)
        return BernsteinPoly(a._c + b._c, self.domain, self.dim)

    __radd__ = __add__

    def __neg__(self):
        return BernsteinPoly(-self._c, self.domain, self.dim)

    def __sub__(self, other):
        other = self._coerce(other)
        if other is NotImplemented:
            return other
        return self + (-other)

    def __rsub__(self, other):
        return (-self) + other

    def __mul__(self, other):
        if np.isscalar(other):
            return BernsteinPoly(self._c * float(other), self.domain, self.dim)
        other = self._coerce(other)
        if other is NotImplemented:
            return other
        return BernsteinPoly(bernstein_product(self._c, other._c, self.domain), self.domain, self.dim)

    __rmul__ = __mul__

    def __truediv__(self, scalar: float):
        return BernsteinPoly(self._c / float(scalar), self.domain, self.dim)

    def elevate(self, degree) -> BernsteinPoly:
        """The same polynomial written at a higher degree (per-dim tuple/int for box, int simplex).

        Elevation is the product with the constant 1 of degree ``degree - self.degree``.
        """
        target = self._norm_degree(degree)
        if self.domain == "simplex" and self._c.ndim == 0:
            return self  # dim 1 cannot occur (dim >= 2), kept for safety
        cur = tuple(s - 1 for s in self._c.shape)
        if any(t < c for t, c in zip(target, cur)):
            raise ValueError(f"cannot elevate degree {self.degree} to lower degree {degree}")
        if target == cur:
            return self
        ones = np.ones(tuple(t - c + 1 for t, c in zip(target, cur)))
        if self.domain == "simplex":
            ones = np.where(valid_mask("simplex", ones.shape), ones, 0.0)
        return BernsteinPoly(bernstein_product(self._c, ones, self.domain), self.domain, self.dim)

    def to_monomials(self, tol: float = 0.0) -> dict[tuple[int, ...], float]:
        """Monomial coefficients ``{exponent tuple: beta}`` (seed form; may be ill-conditioned).

        Box: the unique monomial expansion.  Simplex: the homogeneous form of total degree n,
        ``sum_alpha c_alpha (n!/prod alpha_i!) theta^alpha``, which is valid on the simplex (and
        is what seed eq. 8 integrates term by term).
        """
        if self.domain == "box":
            a = self._c
            for ax, s in enumerate(a.shape):
                a = np.moveaxis(np.tensordot(_bern_to_mono(s - 1), a, axes=([1], [ax])), 0, ax)
            return {tuple(int(i) for i in idx): float(a[idx]) for idx in np.ndindex(a.shape) if abs(a[idx]) > tol}
        ls = log_scale("simplex", self._c.shape)
        return {k: v * math.exp(ls[k[:-1]]) for k, v in self.terms() if abs(v) > tol}

    def __repr__(self):
        return f"BernsteinPoly(domain={self.domain!r}, dim={self.dim}, degree={self.degree})"


# ---------------------------------------------------------------------------- helpers


def _box_basis(n: int, t: np.ndarray) -> np.ndarray:
    """``B_{k,n}(t)`` for k = 0..n, shape (M, n+1); stable for large n (log space)."""
    k = np.arange(n + 1)
    lc = gammaln(n + 1) - gammaln(k + 1) - gammaln(n - k + 1)
    return np.exp(lc[None, :] + xlogy(k[None, :], t[:, None]) + xlog1py((n - k)[None, :], -t[:, None]))


@functools.lru_cache(maxsize=128)
def _mono_to_bern(n: int) -> np.ndarray:
    """M[k, j] = C(k,j)/C(n,j): Bernstein coefficients of t^j at degree n."""
    k, j = np.arange(n + 1)[:, None], np.arange(n + 1)[None, :]
    with np.errstate(invalid="ignore"):
        m = np.exp(
            gammaln(k + 1)
            - gammaln(j + 1)
            - gammaln(np.maximum(k - j, 0) + 1)
            - (gammaln(n + 1) - gammaln(j + 1) - gammaln(n - j + 1))
        )
    return np.where(k >= j, m, 0.0)


@functools.lru_cache(maxsize=128)
def _bern_to_mono(n: int) -> np.ndarray:
    """A[j, k] = (-1)^{j-k} C(n,k) C(n-k, j-k): monomial coefficients of B_{k,n}."""
    out = np.zeros((n + 1, n + 1))
    for k in range(n + 1):
        for j in range(k, n + 1):
            out[j, k] = (-1) ** (j - k) * math.comb(n, k) * math.comb(n - k, j - k)
    return out


def bernstein_product(a: np.ndarray, b: np.ndarray, domain: str) -> np.ndarray:
    """Bernstein coefficients of the product of two polynomials on ``domain``.

    With scaled coefficients ``d = c * C(n, k)`` the product is a plain convolution
    (``C(n,i)C(m,j)/C(n+m,i+j)`` is a hypergeometric weight in [0,1], so nothing cancels that the
    polynomials do not cancel themselves).  Direct, not FFT, convolution: FFT error is relative to
    the largest scaled entry, which would wreck the small edge coefficients of high degrees.
    """
    if a.ndim == 0:
        return a * b
    if domain == "box" and all(min(x, y) == 1 for x, y in zip(a.shape, b.shape)):
        # Every axis has degree 0 in one factor (a constant, or factors over disjoint variables):
        # the box basis is a tensor product, so the product is the broadcast outer product, exactly.
        return a * b
    out_shape = tuple(x + y - 1 for x, y in zip(a.shape, b.shape))
    la, lb = log_scale(domain, a.shape), log_scale(domain, b.shape)
    lo = log_scale(domain, out_shape)
    if la.max() + lb.max() < MAX_LOG_SCALE:
        e = convolve(a * np.exp(la), b * np.exp(lb), mode="full", method="direct")
        mask = np.isfinite(lo)
        return np.where(mask, e * np.exp(np.where(mask, -lo, 0.0)), 0.0)
    # Large degrees: shift-add over the entries of the smaller factor, weights in log space.
    if b.size > a.size:
        a, b, la, lb = b, a, lb, la
    out = np.zeros(out_shape)
    amask = np.isfinite(la)
    for j in zip(*np.nonzero(b)):
        sl = tuple(slice(ji, ji + s) for ji, s in zip(j, a.shape))
        logw = np.where(amask, la + lb[j] - np.where(amask, lo[sl], 0.0), -np.inf)
        out[sl] += b[j] * a * np.exp(logw)
    return out


# ---------------------------------------------------------------------------- factored products


class FactoredPoly:
    """A product of box polynomials over disjoint subsets of the variables.

    A likelihood that is a product over groups of parameters (seed Example 1, SeaGrid:
    ``P_west = (1 - 0.3 theta_h) (1 - 0.6 theta_v)``) declares itself factored with this class,
    so a factored :class:`~hybridsa.beliefs.polynomial.PolynomialBelief` never forms the dense
    tensor.  Variables not named are a factor 1.

    Args:
        factors: ``{variable indices: BernsteinPoly}`` or a sequence of such pairs; the poly over
            ``vars`` is a box poly of ``dim == len(vars)`` whose axis i is variable ``vars[i]``.
        dim: total number of variables N.
    """

    __slots__ = ("_dense", "dim", "domain", "factors")

    def __init__(self, factors, dim: int):
        # Fast paths first (a likelihood builds one FactoredPoly per belief update): a list of pairs, variables
        # given as a plain int or a tuple of ints.
        items = (
            factors if type(factors) in (list, tuple) else factors.items() if isinstance(factors, Mapping) else factors
        )
        out, seen = [], set()
        for vars_, poly in items:
            if type(vars_) is int:
                vars_ = (vars_,)
            elif type(vars_) is not tuple or not all(type(v) is int for v in vars_):
                vars_ = (int(vars_),) if np.isscalar(vars_) else tuple(int(v) for v in vars_)
            if not isinstance(poly, BernsteinPoly) or poly.domain != "box" or poly.dim != len(vars_):
                raise ValueError(f"factor over {vars_} must be a box BernsteinPoly of dim {len(vars_)}")
            vset = set(vars_)
            if seen & vset or min(vars_) < 0 or max(vars_) >= dim:
                raise ValueError(f"factor variables {vars_} overlap another factor or leave 0..{dim - 1}")
            seen |= vset
            out.append((vars_, poly))
        self.factors: tuple[tuple[tuple[int, ...], BernsteinPoly], ...] = tuple(out)
        self.dim, self.domain = int(dim), "box"
        self._dense: BernsteinPoly | None = None

    def __call__(self, theta):
        th = np.asarray(theta, dtype=float)
        val = 1.0
        for vars_, p in self.factors:
            val = val * p(th[..., list(vars_)])
        return val

    def __mul__(self, other):
        if np.isscalar(other):
            (v0, p0), *rest = self.factors
            return FactoredPoly([(v0, p0 * float(other))] + rest, self.dim)
        if isinstance(other, BernsteinPoly):
            other = FactoredPoly([(tuple(range(other.dim)), other)], other.dim)
        if not isinstance(other, FactoredPoly) or other.dim != self.dim:
            return NotImplemented
        groups = [(v, p) for v, p in self.factors]
        for v, p in other.factors:
            groups.append((v, p))
        return FactoredPoly(merge_factors(groups), self.dim)

    __rmul__ = __mul__

    def to_dense(self) -> BernsteinPoly:
        """The dense box polynomial over all N variables (exponential in N; for validation).

        Memoised: a model's validation and its lowering both ask for it (it was half of the
        SeaGrid build time).  The factors are immutable tuples, so the memo cannot go stale.
        """
        if self._dense is None:
            allv = tuple(range(self.dim))
            out = BernsteinPoly.constant(1.0, "box", self.dim)
            for v, p in self.factors:
                out = out * embed(p, v, allv)
            self._dense = out
        return self._dense

    def __repr__(self):
        return f"FactoredPoly(dim={self.dim}, factors={[v for v, _ in self.factors]})"


def embed(poly: BernsteinPoly, sub_vars: Sequence[int], group_vars: Sequence[int]) -> BernsteinPoly:
    """Lift a box poly over ``sub_vars`` to one over ``group_vars`` (degree 0 in the others).

    Args:
        poly: box poly, axis i is variable ``sub_vars[i]``.
        sub_vars: its variables (a subset of ``group_vars``).
        group_vars: the target variable order.
    """
    pos = {v: i for i, v in enumerate(sub_vars)}
    if not set(sub_vars) <= set(group_vars):
        raise ValueError(f"variables {sub_vars} are not inside {group_vars}")
    order = [pos[v] for v in group_vars if v in pos]
    c = np.transpose(poly.coeffs, order)
    shape, it = [], iter(c.shape)
    for v in group_vars:
        shape.append(next(it) if v in pos else 1)
    return BernsteinPoly(c.reshape(shape), "box", len(group_vars))


def merge_factors(items: Sequence[tuple[tuple[int, ...], BernsteinPoly]]):
    """Merge (vars, poly) pairs whose variable sets overlap into products over their union.

    Returns:
        a list of (sorted vars, poly) pairs over disjoint variable sets.
    """
    items = list(items)
    merged = True
    while merged:
        merged = False
        for i, j in itertools.combinations(range(len(items)), 2):
            (vi, pi), (vj, pj) = items[i], items[j]
            if set(vi) & set(vj):
                u = tuple(sorted(set(vi) | set(vj)))
                items[i] = (u, embed(pi, vi, u) * embed(pj, vj, u))
                del items[j]
                merged = True
                break
    return items


def as_factored(poly, dim: int) -> FactoredPoly:
    """Coerce a BernsteinPoly over all variables or a FactoredPoly to a FactoredPoly."""
    if isinstance(poly, FactoredPoly):
        return poly
    if isinstance(poly, BernsteinPoly):
        return FactoredPoly([(tuple(range(poly.dim)), poly)], dim)
    raise TypeError(f"expected BernsteinPoly or FactoredPoly, got {type(poly).__name__}")
