"""Exact polynomial beliefs over static parameters theta (seed Ch.5 HP^2-MDP, Ch.7).

The posterior after observed transitions is ``prior * prod_t T(s_t, a_t, s_{t+1})(theta)``,
normalised: a polynomial, kept in the Bernstein basis (:mod:`hybridsa.beliefs.bernstein`).  Each
update multiplies by the transition polynomial, integrates in closed form (seed eq. 5 on the box,
the Dirichlet integral eq. 7-8 on the simplex), stores the density normalised and adds
``log(integral)`` to ``log_evidence`` -- so nothing under/overflows after thousands of updates.

Factored beliefs: with ``groups`` (a partition of the parameter indices, box only) the posterior
is a product of per-group densities.  A likelihood given as a
:class:`~hybridsa.beliefs.bernstein.FactoredPoly` multiplies each factor into the group holding
its variables; a factor that spans several groups merges them (outer product) first.  A plain
:class:`BernsteinPoly` over all N variables couples everything and merges all groups.

Sampling (``last_sampling_method`` says which path ran, and a DEBUG log line too):
``'mixture'`` (non-negative coefficients: pick a Beta-product/Dirichlet component by weight, draw
it), ``'elevated-mixture'`` (signed coefficients made non-negative by bounded degree elevation),
``'cdf-inversion'`` (1-D groups proven non-negative: exact Bernstein CDF inverted), ``'mcmc'``
(seed Ch.5 Sec. 5.1.1 Metropolis-Hastings on ``max(p, 0)``, last resort).  Several groups with
different paths give e.g. ``'mixture+mcmc'``.  The draws themselves live in
:mod:`hybridsa.beliefs.bernstein_sampling`.

Backends: ``backend="compiled"`` (default) runs the per-group products and normalisation, the degree
reductions, the moments and the mixture draws through the numba kernels of
:mod:`hybridsa.beliefs.bernstein_kernels` and :mod:`hybridsa.beliefs.bernstein_reduce_kernels`;
``backend="python"`` is the numpy reference they are tested against (tests/beliefs/test_compiled_polynomial.py:
same moments to 1e-12, same log-evidence to 1e-10; the mixture draws consume the generator identically).
Group merging, reduction diagnostics, the signed-coefficient samplers and the features stay numpy in both.
"""

from __future__ import annotations

import functools
import logging
import math
from collections.abc import Callable, Hashable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from hybridsa.beliefs import bernstein_kernels as bk
from hybridsa.beliefs import bernstein_reduce_kernels as brk
from hybridsa.beliefs.bernstein import BernsteinPoly, FactoredPoly, as_factored, embed
from hybridsa.beliefs.bernstein_ops import certify_range, kl_divergence, project_ols, project_positive, to_vec
from hybridsa.beliefs.bernstein_sampling import SamplerSettings, cdf_draw, mcmc_draw, mixture_draw
from hybridsa.beliefs.mixture_table import MixtureTable, polynomial_table
from hybridsa.types import ImpossibleObservation

log = logging.getLogger(__name__)
BACKENDS = ("compiled", "python")


@dataclass(frozen=True)
class ReductionReport:
    """What a degree reduction did.

    Attributes:
        method: ``'ols'`` or ``'positive'``.
        from_degree / to_degree: the belief's degree before and after.
        l2_error: ``||p - q||_{L2}`` of the (joint) densities, exact.
        rel_l2_error: ``l2_error / ||p||_{L2}``.
        kl_error: ``KL(p || q+)`` by quadrature (``q+``: the positive part of q, renormalised).
        negative_mass: share of ``|q|``'s mass where ``q < 0`` (0 for ``'positive'``).
        mean_shift: shape (N,), ``mean(q) - mean(p)``.
        min_coeff: smallest Bernstein coefficient of the reduced density.
    """

    method: str
    from_degree: Any
    to_degree: Any
    l2_error: float
    rel_l2_error: float
    kl_error: float
    negative_mass: float
    mean_shift: np.ndarray = field(repr=False)
    min_coeff: float = 0.0


def default_feature_degree(domain: str, dim: int) -> int:
    """Degree of the default feature weights: about <= 256 weights, between 1 and 8."""
    for d in range(8, 0, -1):
        count = (d + 1) ** dim if domain == "box" else math.comb(d + dim - 1, dim - 1)
        if count <= 256:
            return d
    return 1


class PolynomialBelief:
    """An immutable exact posterior over theta on the box [0,1]^N or the simplex.

    Args:
        domain: ``'box'`` or ``'simplex'``.
        dim: N (parameters on the box, components on the simplex).
        density: prior; ``None`` is uniform.  A :class:`BernsteinPoly` (normalised here) or, for a
            factored box belief, a :class:`FactoredPoly` whose factors lie within the groups.
        likelihood: ``likelihood(s, a, s2, o) -> BernsteinPoly | FactoredPoly``, the model's
            transition polynomial ``T(s, a, s2)(theta)``; needed by :meth:`update`.
        degree_cap: reduce automatically when a degree exceeds it (int, or per-dim tuple on the
            box), down to ``reduce_to`` (default the cap) with ``reduce_method``.
        groups: partition of ``range(dim)`` (box only); the posterior stays a product over groups.
        sampler_settings: :class:`SamplerSettings`.
        reduce_method: ``'positive'`` (default: keeps exact sampling) or ``'ols'`` (the seed's).
        reduce_to: target degree of automatic reductions (hysteresis); default ``degree_cap``.
        log_evidence: starting log-evidence.
        reduce_every: the seed's schedule (Ch.5, "after a fixed number of steps, we use ordinary
            least-squares to fit our belief ... to a polynomial of a lower degree"): every
            ``reduce_every``-th update reduces to ``reduce_to`` (or ``degree_cap``) with
            ``reduce_method``, whatever the degree.  None (default): only the cap triggers.
            ``reduce_method='nnls'`` is accepted as a name for ``'positive'``.
        backend: ``'compiled'`` (default: numba kernels) or ``'python'`` (the numpy reference); see the
            module docstring.  Posteriors, reductions and marginals keep it.
    """

    def __init__(
        self,
        domain: str = "box",
        dim: int = 1,
        density=None,
        likelihood: Callable | None = None,
        degree_cap=None,
        groups: Sequence[Sequence[int]] | None = None,
        sampler_settings: SamplerSettings | None = None,
        reduce_method: str = "positive",
        reduce_to=None,
        log_evidence: float = 0.0,
        reduce_every: int | None = None,
        backend: str = "compiled",
    ):
        if backend not in BACKENDS:
            raise ValueError(f"backend must be one of {BACKENDS}, got {backend!r}")
        reduce_method = "positive" if reduce_method == "nnls" else reduce_method
        if reduce_method not in ("ols", "positive"):
            raise ValueError(f"reduce_method must be 'ols' or 'positive' ('nnls'), got {reduce_method!r}")
        if reduce_every is not None:
            if int(reduce_every) != reduce_every or reduce_every < 1:
                raise ValueError(
                    f"reduce_every must be a positive int (updates between reductions), got {reduce_every!r}"
                )
            if reduce_to is None and degree_cap is None:
                raise ValueError("reduce_every needs a target degree: give reduce_to (or degree_cap)")
        BernsteinPoly.constant(1.0, domain, dim)  # validates domain/dim
        if domain == "simplex" and groups is not None and len(groups) != 1:
            raise ValueError("a simplex belief cannot be factored: its components are coupled by sum = 1")
        if groups is None:
            if isinstance(density, FactoredPoly):
                covered = {v for vs, _ in density.factors for v in vs}
                groups = [vs for vs, _ in density.factors] + [(v,) for v in range(dim) if v not in covered]
            else:
                groups = [tuple(range(dim))]
        groups = [tuple(sorted(int(v) for v in g)) for g in groups]
        if sorted(v for g in groups for v in g) != list(range(dim)) or any(not g for g in groups):
            raise ValueError(f"groups {groups} must partition range({dim})")
        factors = []
        if density is None or (isinstance(density, BernsteinPoly) and len(groups) == 1):
            for g in groups:
                factors.append(
                    (
                        g,
                        density
                        if density is not None
                        else BernsteinPoly.constant(1.0, domain, len(g) if domain == "box" else dim),
                    )
                )
        elif isinstance(density, FactoredPoly):
            if domain != "box" or density.dim != dim:
                raise ValueError("a FactoredPoly density needs domain 'box' of the same dim")
            for g in groups:
                p = BernsteinPoly.constant(1.0, "box", len(g))
                for vs, f in density.factors:
                    if set(vs) <= set(g):
                        p = p * embed(f, vs, g)
                    elif set(vs) & set(g):
                        raise ValueError(f"density factor over {vs} crosses group {g}")
                factors.append((g, p))
        else:
            raise ValueError(
                "a dense BernsteinPoly density couples all variables; pass a FactoredPoly for a factored belief"
            )
        for g, p in factors:
            if p.domain != domain or (domain == "box" and p.dim != len(g)) or (domain == "simplex" and p.dim != dim):
                raise ValueError(f"density lives on {p.domain}/{p.dim}, belief on {domain}/{dim}")
        normed = []
        for g, p in factors:
            z = p.integral()
            if not (z > 0 and math.isfinite(z)):
                raise ValueError(f"prior density over {g} has non-positive integral {z}")
            normed.append((g, p / z))
        self.domain, self.dim, self.backend = domain, int(dim), backend
        self.likelihood, self.degree_cap, self.reduce_method = likelihood, degree_cap, reduce_method
        self.reduce_to = reduce_to
        self.reduce_every = None if reduce_every is None else int(reduce_every)
        self.num_updates = 0  # updates conditioned so far (drives reduce_every)
        self.sampler_settings = sampler_settings or SamplerSettings()
        self._factors = tuple(normed)
        self.log_evidence = float(log_evidence)
        self.last_sampling_method: str | None = None
        self.last_reduction: ReductionReport | None = None
        self._cache: dict = {}

    # ------------------------------------------------------------------ constructors
    @classmethod
    def from_monomials(cls, terms, domain: str, dim: int, **kwargs) -> PolynomialBelief:
        """Prior from the seed's monomial form ``{exponents: beta}`` (normalised here)."""
        return cls(domain, dim, density=BernsteinPoly.from_monomials(terms, domain, dim), **kwargs)

    @classmethod
    def from_bernstein(cls, coeffs, domain: str = "box", dim: int | None = None, **kwargs) -> PolynomialBelief:
        """Prior from a Bernstein coefficient array (layout of :class:`BernsteinPoly`)."""
        p = BernsteinPoly(coeffs, domain, dim)
        return cls(domain, p.dim, density=p, **kwargs)

    def _replace(self, factors, log_evidence: float) -> PolynomialBelief:
        new = object.__new__(PolynomialBelief)
        new.__dict__.update(self.__dict__)
        new._factors, new.log_evidence = tuple(factors), float(log_evidence)
        new.num_updates = self.num_updates
        new.last_sampling_method, new.last_reduction, new._cache = None, self.last_reduction, {}
        return new

    # ------------------------------------------------------------------ structure
    @property
    def groups(self) -> tuple[tuple[int, ...], ...]:
        """The current variable groups (a coupling likelihood may have merged some)."""
        return tuple(g for g, _ in self._factors)

    @property
    def factors(self) -> tuple[tuple[tuple[int, ...], BernsteinPoly], ...]:
        """``((vars, normalised density over vars), ...)``; one entry for a dense belief."""
        return self._factors

    @property
    def density(self) -> BernsteinPoly:
        """The dense normalised posterior density (for a factored belief: the outer product)."""
        if "density" not in self._cache:
            if len(self._factors) == 1:
                self._cache["density"] = self._factors[0][1]
            else:
                self._cache["density"] = FactoredPoly(self._factors, self.dim).to_dense()
        return self._cache["density"]

    @property
    def degree(self):
        """Box: per-variable degrees (tuple of N ints); simplex: the total degree (int)."""
        if self.domain == "simplex":
            return self._factors[0][1].degree
        deg = [0] * self.dim
        for g, p in self._factors:
            for v, d in zip(g, p.degree):
                deg[v] = d
        return tuple(deg)

    def key(self, decimals: int = 10) -> tuple:
        """A canonical hashable key: the groups with their rounded normalised Bernstein coefficients.

        Equal posteriors reached by different histories (e.g. the same outcome counts in another
        order) get equal keys, which the exact solver uses to share one entry.
        """
        return tuple((g, p.coeffs.shape, np.round(p.coeffs, decimals).tobytes()) for g, p in self._factors)

    def to_monomial(self, tol: float = 0.0) -> dict:
        """The normalised density in the seed's monomial form (ill-conditioned at high degree)."""
        return self.density.to_monomials(tol)

    # ------------------------------------------------------------------ conditioning
    def _coerce_lik(self, poly):
        if self.domain == "simplex":
            if not isinstance(poly, BernsteinPoly) or poly.domain != "simplex" or poly.dim != self.dim:
                raise ValueError(
                    f"a simplex belief of dim {self.dim} needs a simplex BernsteinPoly likelihood, got {poly!r}"
                )
            return [(tuple(range(self.dim)), poly)]
        if isinstance(poly, BernsteinPoly) and (poly.domain != "box" or poly.dim != self.dim):
            raise ValueError(f"likelihood lives on {poly.domain}/{poly.dim}, belief on box/{self.dim}")
        return list(as_factored(poly, self.dim).factors)

    @staticmethod
    def _merged(factors: list, lik) -> list:
        """``factors`` with the groups that a likelihood factor couples merged (outer product, box)."""
        for vs, _ in lik:
            hit = [i for i, (g, _) in enumerate(factors) if set(g) & set(vs)]
            if len(hit) > 1:  # the likelihood couples groups: merge them (outer product)
                u = tuple(sorted(v for i in hit for v in factors[i][0]))
                merged = BernsteinPoly.constant(1.0, "box", len(u))
                for i in hit:
                    merged = merged * embed(factors[i][1], factors[i][0], u)
                factors = [f for i, f in enumerate(factors) if i not in hit] + [(u, merged)]
        return factors

    def _multiply(self, poly):
        """Unnormalised per-group products: (factors with merged groups, {group idx: product})."""
        lik = self._coerce_lik(poly)
        factors = list(self._factors)
        if self.domain == "box":
            factors = self._merged(factors, lik)
        per_group: dict[int, BernsteinPoly] = {}
        for vs, f in lik:
            gi = next(i for i, (g, _) in enumerate(factors) if set(vs) <= set(g))
            g = factors[gi][0]
            f_g = embed(f, vs, g) if self.domain == "box" else f
            per_group[gi] = per_group[gi] * f_g if gi in per_group else factors[gi][1] * f_g
        return factors, per_group

    def _products_compiled(self, poly, normalise: bool):
        """:meth:`_multiply` through the product kernel: ``(factors with merged groups, {group idx: (coefficients,
        z)})``, z the integral of the unnormalised product; with ``normalise`` the coefficients are divided by z
        (when it is positive and finite).  Per-update Python overhead matters here (a factored update of small
        groups costs a few microseconds of kernel time), hence the plain loops and the cached layouts."""
        lik = self._coerce_lik(poly)
        factors = list(self._factors)
        dom = self.domain
        if dom == "simplex":
            todo = {0: [f._c for _, f in lik]}
        else:
            gmap, gpos = _group_index(tuple([g for g, _ in factors]))
            hit = [gpos.get(vs) for vs, _ in lik]
            if None not in hit and len(set(hit)) == len(hit):  # fast path: each factor is exactly one group
                return factors, {
                    gi: bk.product(dom, factors[gi][1]._c, f._c, normalise) for gi, (_, f) in zip(hit, lik)
                }
            for vs, _ in lik:
                if len(vs) > 1 and any(gmap[v] != gmap[vs[0]] for v in vs):
                    factors = self._merged(factors, lik)
                    gmap, gpos = _group_index(tuple([g for g, _ in factors]))
                    break
            todo = {}
            for vs, f in lik:
                gi = gmap[vs[0]]
                fc = f._c
                if vs != factors[gi][0]:  # a factor over part of the group (or in another order): embed it
                    perm, shape = _embed_layout(vs, factors[gi][0], fc.shape)
                    fc = bk.read_only(fc if perm is None else np.transpose(fc, perm)).reshape(shape)
                if gi in todo:
                    todo[gi].append(fc)
                else:
                    todo[gi] = [fc]
        out = {}
        for gi, fcs in todo.items():
            c, last = factors[gi][1]._c, len(fcs) - 1
            for k, fc in enumerate(fcs):
                c, z = bk.product(dom, c, fc, normalise and k == last)
            out[gi] = (c, z)
        return factors, out

    def _condition(self, poly, transition=None, reduce: bool = True) -> PolynomialBelief:
        log_z = 0.0
        if self.backend == "compiled":
            factors, prods = self._products_compiled(poly, normalise=True)
            for gi, (c, z) in prods.items():
                g = factors[gi][0]
                if not math.isfinite(z):  # an overflow: the reference's BernsteinPoly(product) says the same
                    raise ValueError("Bernstein coefficients must be finite")
                if not z > 0.0:  # (z is finite, so every coefficient is)
                    s, a, obs = transition if transition is not None else (None, None, None)
                    raise ImpossibleObservation(self, s, a, obs, detail=f"evidence {z!r} over parameters {g}")
                dim = len(g) if self.domain == "box" else self.dim
                factors[gi] = (g, BernsteinPoly._trusted(c, self.domain, dim))
                log_z += math.log(z)
        else:
            factors, per_group = self._multiply(poly)
            for gi, prod in per_group.items():
                z = prod.integral()
                if not (z > 0.0 and math.isfinite(z)) or not np.any(prod.coeffs):
                    s, a, obs = transition if transition is not None else (None, None, None)
                    raise ImpossibleObservation(
                        self, s, a, obs, detail=f"evidence {z!r} over parameters {factors[gi][0]}"
                    )
                factors[gi] = (factors[gi][0], prod / z)
                log_z += math.log(z)
        new = self._replace(factors, self.log_evidence + log_z)
        new.num_updates = self.num_updates + 1
        if reduce and self.reduce_every is not None and new.num_updates % self.reduce_every == 0:
            target = self.reduce_to if self.reduce_to is not None else self.degree_cap
            if new._exceeds(target):
                new, report = new.reduce_degree(target, self.reduce_method, diagnostics=False)
                log.debug(
                    "PolynomialBelief: scheduled reduction after %d updates (%s): %s",
                    new.num_updates,
                    self.reduce_method,
                    report,
                )
        if reduce and self.degree_cap is not None and new._exceeds(self.degree_cap):
            target = self.reduce_to if self.reduce_to is not None else self.degree_cap
            # diagnostics=False: the report's KL quadrature and squared densities cost ~1000x the
            # update on dense N-D groups (benchmarks/speed/belief_scaling.py), and only a DEBUG line reads them.
            new, report = new.reduce_degree(target, self.reduce_method, diagnostics=False)
            log.debug(
                "PolynomialBelief: degree cap %s exceeded, reduced (%s): %s",
                self.degree_cap,
                self.reduce_method,
                report,
            )
        return new

    def condition(self, poly) -> PolynomialBelief:
        """Bayes' rule with a polynomial likelihood (seed eq. 4-9), exact and normalised.

        Args:
            poly: ``BernsteinPoly`` over all N variables, or a ``FactoredPoly`` (box).

        Returns:
            the posterior; ``log_evidence`` grows by ``log E_b[poly]``.

        Raises:
            ImpossibleObservation: when the product is identically zero (or has no positive mass).
        """
        return self._condition(poly)

    def update(self, s: Hashable, a: int, s2: Hashable, o: Hashable | None = None) -> PolynomialBelief:
        """Condition on the transition ``(s, a, s2)`` via the bound likelihood (keeps it bound)."""
        if self.likelihood is None:
            raise ValueError(
                "PolynomialBelief.update needs a likelihood: construct the belief with "
                "likelihood=lambda s, a, s2, o: <transition BernsteinPoly>, or call condition(poly)"
            )
        poly = self.likelihood(s, a, s2, o)
        return self._condition(poly, transition=(s, a, s2 if o is None else (s2, o)))

    def expected(self, poly) -> float:
        """``E_b[poly(theta)]``: the posterior predictive probability of a transition."""
        if self.backend == "compiled":
            _, prods = self._products_compiled(poly, normalise=False)
            return float(np.prod([z for _, z in prods.values()]))
        _, per_group = self._multiply(poly)
        return float(np.prod([p.integral() for p in per_group.values()]))

    def variance_after(self, likelihoods: Sequence) -> np.ndarray:
        """Expected posterior variance ``sum_k E_b[L_k] Var(theta | b L_k)`` (seed Ch.7 eq. 7).

        Args:
            likelihoods: the outcome polynomials of one action (they sum to 1).

        Returns:
            shape (N,), per-parameter expected posterior variance (sum it for the seed's scalar).
        """
        out = np.zeros(self.dim)
        for lik in likelihoods:
            try:
                post = self._condition(lik, reduce=False)
            except ImpossibleObservation:
                continue  # an outcome of probability 0 contributes nothing
            out += math.exp(post.log_evidence - self.log_evidence) * post.var()
        return out

    def _exceeds(self, cap) -> bool:
        deg = self.degree
        if self.domain == "simplex":
            return deg > int(cap)
        caps = (int(cap),) * self.dim if np.isscalar(cap) else tuple(cap)
        return any(d > c for d, c in zip(deg, caps))

    # ------------------------------------------------------------------ moments
    def _moments(self):
        """(mean (N,), second-moment matrix (N,N)) from the mixture weights, closed form."""
        if "mom" in self._cache:
            return self._cache["mom"]
        mean, m2 = np.zeros(self.dim), np.zeros((self.dim, self.dim))
        for g, p in self._factors:
            if self.backend == "compiled":
                mu, mm = bk.group_moments(p)
                if self.domain == "box":
                    mean[list(g)] = mu
                    m2[np.ix_(g, g)] = mm
                else:
                    mean[:], m2[:] = mu, mm
                continue
            w = p.weights()
            if self.domain == "box":
                mus = [(np.arange(s) + 1.0) / (s + 1.0) for s in w.shape]  # Beta(k+1, n-k+1) means
                sq = [(np.arange(s) + 1.0) * (np.arange(s) + 2.0) / ((s + 1.0) * (s + 2.0)) for s in w.shape]
                for i, vi in enumerate(g):
                    wi = w.sum(axis=tuple(a for a in range(w.ndim) if a != i))
                    mean[vi], m2[vi, vi] = wi @ mus[i], wi @ sq[i]
                    for j in range(i + 1, len(g)):
                        wij = w.sum(axis=tuple(a for a in range(w.ndim) if a not in (i, j)))
                        m2[vi, g[j]] = m2[g[j], vi] = mus[i] @ wij @ mus[j]
            else:
                n = p.degree
                idx = np.argwhere(p.valid_mask())
                full = np.concatenate([idx, n - idx.sum(1, keepdims=True)], axis=1) + 1.0  # Dirichlet alphas
                wv = w[p.valid_mask()]
                a0 = n + self.dim
                mean[:] = wv @ full / a0
                m2[:] = (full * wv[:, None]).T @ full / (a0 * (a0 + 1.0))
                m2[np.diag_indices(self.dim)] += wv @ full / (a0 * (a0 + 1.0))
        for gi, (g, _) in enumerate(self._factors):  # independent groups: E[xy] = E[x]E[y]
            for h, _ in self._factors[gi + 1 :]:
                m2[np.ix_(g, h)] = np.outer(mean[list(g)], mean[list(h)])
                m2[np.ix_(h, g)] = m2[np.ix_(g, h)].T
        self._cache["mom"] = (mean, m2)
        return mean, m2

    def mean(self) -> np.ndarray:
        """Posterior mean, shape (N,)."""
        return self._moments()[0].copy()

    def cov(self) -> np.ndarray:
        """Posterior covariance, shape (N, N)."""
        mean, m2 = self._moments()
        return m2 - np.outer(mean, mean)

    def var(self) -> np.ndarray:
        """Posterior variance per parameter, shape (N,) (seed Ch.7 eq. 9 termwise)."""
        return np.maximum(np.diag(self.cov()).copy(), 0.0)

    def pdf(self, theta) -> np.ndarray | float:
        """Posterior density at ``theta`` ((N,) or (M, N)); 0 outside the domain."""
        th = np.asarray(theta, dtype=float)
        single = th.ndim == 1
        th = np.atleast_2d(th)
        out = np.ones(len(th))
        for g, p in self._factors:
            out *= p(th[:, list(g)]) if self.domain == "box" else p(th)
        if self.domain == "box":
            inside = np.all((th >= 0) & (th <= 1), axis=1)
        else:
            inside = np.all(th >= -1e-12, axis=1) & (np.abs(th.sum(1) - 1.0) <= 1e-9)
        out = np.where(inside, out, 0.0)
        return float(out[0]) if single else out

    def marginal(self, i: int) -> PolynomialBelief:
        """The marginal of ``theta_i`` as a 1-D box belief (it has :meth:`cdf` and :meth:`pdf`).

        Box: coefficients summed over the other axes.  Simplex: ``theta_i`` is a mixture of
        ``Beta(alpha_i+1, n-alpha_i+N-1)``, i.e. a Bernstein polynomial of degree ``n+N-2``.
        """
        if self.domain == "box":
            g, p = next((g, p) for g, p in self._factors if i in g)
            ax = g.index(i)
            w = p.weights().sum(axis=tuple(a for a in range(p.dim) if a != ax))
            c = w * w.size
        else:
            p = self._factors[0][1]
            n, big = p.degree, p.degree + self.dim - 2
            idx = np.argwhere(p.valid_mask())
            ai = idx[:, i] if i < self.dim - 1 else n - idx.sum(1)
            c = np.zeros(big + 1)
            np.add.at(c, ai, p.weights()[p.valid_mask()] * (big + 1))
        return PolynomialBelief(
            "box",
            1,
            density=BernsteinPoly(c, "box", 1),
            sampler_settings=self.sampler_settings,
            backend=self.backend,
        )

    def cdf(self, x) -> np.ndarray | float:
        """CDF of a 1-D box belief (exact: the antiderivative is Bernstein of degree n+1)."""
        if self.domain != "box" or self.dim != 1:
            raise ValueError("cdf is defined for 1-D box beliefs; use marginal(i).cdf")
        p = self._factors[0][1]
        c = np.concatenate([[0.0], np.cumsum(p.coeffs)]) / p.coeffs.size
        xs = np.asarray(x, dtype=float)
        vals = BernsteinPoly(c, "box", 1)(np.clip(xs, 0, 1).reshape(-1, 1))
        return float(vals[0]) if xs.ndim == 0 else vals.reshape(xs.shape)

    # ------------------------------------------------------------------ features
    def features(self, spec=None) -> np.ndarray:
        """Fixed-length vector: normalised Bernstein weights at a fixed degree, then mean, var.

        Args:
            spec: ``None`` (:func:`default_feature_degree`), an int degree, or
                ``{'degree': d, 'joint': bool}``; ``joint=False`` (box) uses the per-parameter
                marginal weights (N*(d+1)), the default once the joint tensor would exceed 4096.
                Higher degrees are reduced by the L2 projection, lower ones elevated.

        Returns:
            shape ``(W + 2N,)`` where W depends only on domain, dim and spec.
        """
        spec = spec if isinstance(spec, dict) else {"degree": spec}
        d = spec.get("degree") or default_feature_degree(self.domain, self.dim)
        joint = spec.get("joint", self.domain == "simplex" or (d + 1) ** self.dim <= 4096)
        key = ("feat", d, joint)
        if key in self._cache:
            return self._cache[key].copy()

        def at_degree(p: BernsteinPoly) -> BernsteinPoly:
            return project_ols(p, d) if np.max(p.degree) > d else p.elevate(d)

        if self.domain == "simplex":
            q = at_degree(self._factors[0][1])
            w = to_vec(q) * q.basis_integral()
        elif joint:
            parts = []
            for g, p in self._factors:
                q = at_degree(p)
                parts.append((g, BernsteinPoly(q.weights(), "box", q.dim)))
            w = FactoredPoly(parts, self.dim).to_dense().coeffs.ravel()
        else:
            w = np.concatenate([at_degree(self.marginal(i).density).weights().ravel() for i in range(self.dim)])
        out = np.concatenate([w, self.mean(), self.var()])
        self._cache[key] = out
        return out.copy()

    # ------------------------------------------------------------------ degree reduction
    def reduce_degree(
        self, degree, method: str = "ols", diagnostics: bool = True
    ) -> tuple[PolynomialBelief, ReductionReport]:
        """Project the density onto a lower degree.

        Args:
            degree: target (int, or per-parameter tuple on the box; groups take their entries).
            method: ``'ols'`` -- the seed's least-squares projection (Ch.5 eq. 5.1-5.6) in N-D /
                on the simplex, integral-preserving, may turn coefficients negative; or
                ``'positive'`` -- the L2-closest non-negative-coefficient polynomial (NNLS),
                renormalised, so the result stays a Beta/Dirichlet mixture.
            diagnostics: compute the report's ``l2_error``, ``rel_l2_error``, ``kl_error``,
                ``negative_mass`` and ``mean_shift`` (quadrature, squared densities and moments:
                far costlier than the projection on dense N-D groups); ``False`` leaves them NaN,
                as automatic reductions under ``degree_cap`` do.

        Returns:
            ``(reduced belief, ReductionReport)``; log_evidence is unchanged.
        """
        method = "positive" if method == "nnls" else method
        if method not in ("ols", "positive"):
            raise ValueError(f"method must be 'ols' or 'positive' ('nnls'), got {method!r}")
        compiled = self.backend == "compiled"
        if compiled:  # the kernels return the renormalised projection
            proj = brk.reduce_ols if method == "ols" else brk.reduce_positive
        else:
            proj = project_ols if method == "ols" else project_positive
        degs = (int(degree),) * self.dim if np.isscalar(degree) else tuple(degree)
        new_f, kl, pp, qq, pq, neg = [], 0.0, 1.0, 1.0, 1.0, 0.0
        for g, p in self._factors:
            tgt = tuple(degs[v] for v in g) if self.domain == "box" else int(degree)
            cur = p.degree if self.domain == "box" else (p.degree,)
            if all(c <= t for c, t in zip(cur, tgt if self.domain == "box" else (tgt,))):
                new_f.append((g, p))
                if diagnostics:
                    n2 = (p * p).integral()
                    pp, qq, pq = pp * n2, qq * n2, pq * n2
                continue
            if self.domain == "box":
                tgt = tuple(min(c, t) for c, t in zip(cur, tgt))
            q = proj(p, tgt)
            if not compiled:
                q = q / q.integral()
            if diagnostics:
                k, ng = kl_divergence(p, q)
                kl, neg = kl + k, max(neg, ng)
                pp, qq, pq = pp * (p * p).integral(), qq * (q * q).integral(), pq * (p * q).integral()
            new_f.append((g, q))
        new = self._replace(new_f, self.log_evidence)
        new.num_updates = self.num_updates
        if diagnostics:
            l2 = math.sqrt(max(pp + qq - 2 * pq, 0.0))
            rel = l2 / math.sqrt(pp)
        else:
            l2 = rel = kl = neg = math.nan
        shift = new.mean() - self.mean() if diagnostics else np.full(self.dim, math.nan)
        report = ReductionReport(
            method, self.degree, new.degree, l2, rel, kl, neg, shift, min(p.min_coeff() for _, p in new_f)
        )
        new.last_reduction = report
        return new, report

    # ------------------------------------------------------------------ sampling
    def sample(self, rng: np.random.Generator, n: int | None = None) -> np.ndarray:
        """Draw theta from the posterior.

        Args:
            rng: the random generator (same seed, same samples).
            n: number of draws, or None for one.

        Returns:
            shape (N,) when ``n is None``, else (n, N).
        """
        m = 1 if n is None else int(n)
        out = np.empty((m, self.dim))
        methods = []
        for g, p in self._factors:
            xs, how = self._sample_group(p, rng, m)
            log.debug("PolynomialBelief.sample: %d draws of parameters %s via %s", m, g, how)
            methods.append(how)
            if self.domain == "box":
                out[:, list(g)] = xs
            else:
                out[:] = xs
        self.last_sampling_method = "+".join(dict.fromkeys(methods))
        return out[0] if n is None else out

    def _sample_group(self, p: BernsteinPoly, rng, n: int):
        st = self.sampler_settings
        forced = st.method
        draw = bk.mixture_draw if self.backend == "compiled" and isinstance(rng, np.random.Generator) else mixture_draw
        if forced in ("auto", "mixture", "elevated-mixture"):
            if p.min_coeff() >= 0 and forced != "elevated-mixture":
                return draw(p, rng, n), "mixture"
            if forced == "mixture":
                raise ValueError(f"mixture sampling needs non-negative coefficients (min {p.min_coeff():.3g})")
            q = self._cache.get(("elev", id(p)))
            if q is None:
                q = p
                for _ in range(st.max_elevation_steps):
                    nd = tuple(min(2 * d + 1, st.max_elevated_degree) for d in np.atleast_1d(q.degree))
                    if nd == tuple(np.atleast_1d(q.degree)):
                        break
                    q = q.elevate(nd if p.domain == "box" else nd[0])
                    if q.min_coeff() >= 0:
                        break
                self._cache[("elev", id(p))] = q
            if q.min_coeff() >= 0:
                return draw(q, rng, n), "elevated-mixture"
            if forced == "elevated-mixture":
                raise ValueError("degree elevation did not make the coefficients non-negative")
        if forced in ("auto", "cdf-inversion") and p.domain == "box" and p.dim == 1 and st.cdf_inversion_1d:
            if certify_range(p, 0.0, np.inf, tol=0.0)[0]:
                return cdf_draw(p, rng, n), "cdf-inversion"
            if forced == "cdf-inversion":
                raise ValueError("CDF inversion needs a density proven non-negative")
        elif forced == "cdf-inversion":
            raise ValueError("CDF inversion is available for 1-D box groups only")
        return mcmc_draw(p, rng, n, st), "mcmc"

    def lower_root(self) -> MixtureTable | None:
        """The posterior as Beta-product / Dirichlet mixture components, for root draws inside the compiled search
        (hybridsa/beliefs/mixture_table.py); None when a group has signed coefficients (then :meth:`sample` draws)."""
        if self.sampler_settings.method not in ("auto", "mixture"):
            return None  # a forced sampler (MCMC, CDF inversion) is what the user asked for
        return polynomial_table(self._factors, self.domain, self.dim)

    def __repr__(self):
        return (
            f"PolynomialBelief(domain={self.domain!r}, dim={self.dim}, degree={self.degree}, "
            f"groups={self.groups}, log_evidence={self.log_evidence:.6g})"
        )


@functools.lru_cache(maxsize=1024)
def _group_index(groups: tuple[tuple[int, ...], ...]) -> tuple[dict[int, int], dict[tuple[int, ...], int]]:
    """``({variable: index of its group}, {group: its index})`` (read them, never change them: they are shared)."""
    return {v: gi for gi, g in enumerate(groups) for v in g}, {g: gi for gi, g in enumerate(groups)}


@functools.lru_cache(maxsize=4096)
def _embed_layout(sub_vars: tuple[int, ...], group_vars: tuple[int, ...], shape: tuple[int, ...]):
    """What :func:`~hybridsa.beliefs.bernstein.embed` does to a coefficient array of ``shape`` over ``sub_vars``:
    ``(axis permutation or None, shape over group_vars)``."""
    if not set(sub_vars) <= set(group_vars):
        raise ValueError(f"variables {sub_vars} are not inside {group_vars}")
    pos = {v: i for i, v in enumerate(sub_vars)}
    order = [pos[v] for v in group_vars if v in pos]
    out = tuple(shape[pos[v]] if v in pos else 1 for v in group_vars)
    return (None if order == sorted(order) else tuple(order)), out
