"""Particle beliefs over a continuous hidden θ: BAMCP-G weights and the BAMCP-PF filter.

* :class:`WeightedParticles` (BAMCP-G, seed Ch.5 eq. 2): M samples θ_m drawn once from the
  prior; only the weights move, ``w_m ∝ T_{θ_m}(s, a, s') w_m``.
* :class:`ParticleFilter` (BAMCP-PF, seed Ch.5 and the Ch.6 cont-MOMDP): the same weighting,
  then systematic resampling, Gaussian jitter N(0, σ²) and projection back into the domain.  An
  optional ``transition_sampler`` lets θ drift (Ch.6: tiredness moves after each human action).

Both are bound to a vectorised ``likelihood(s, a, s2, o, thetas (M, N)) -> (M,)`` of
probabilities.  Randomness is explicit and immutable: each belief carries a
``np.random.SeedSequence`` entropy, and update number ``t`` uses the stream
``SeedSequence(entropy, spawn_key=(0, t))``, so the same seed gives the same posterior and updating
one belief twice with the same data gives identical results.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
from numba import njit
from scipy.special import logsumexp

from hybridsa.beliefs.mixture_table import MixtureTable, particle_table
from hybridsa.beliefs.particle_kernels import resample_jitter, reweigh
from hybridsa.types import ImpossibleObservation, ModelError

Likelihood = Callable[[Any, int, Any, Any, np.ndarray], np.ndarray]
PriorSampler = Callable[[np.random.Generator, int], np.ndarray]
TransitionSampler = Callable[[np.ndarray, Any, int, np.random.Generator], np.ndarray]

DEFAULT_QUANTILES = (0.1, 0.5, 0.9)
_DEPRIVATION = ("raise", "reinvigorate", "keep")
_JITTER_SCALES = ("var", "std")
#: "compiled" (default): the update's sums and draws in numba (particle_kernels.py); "python": the numpy reference
BACKENDS = ("compiled", "python")


def _entropy_of(seed) -> int | None:
    if seed is None:
        return None
    if isinstance(seed, np.random.Generator):
        return int(seed.integers(0, 2**63 - 1))  # consumes the generator, as make_rngs does
    if isinstance(seed, np.random.SeedSequence):
        return int(seed.generate_state(2, np.uint64)[0])
    return int(seed)


def _stream(entropy: int, *key: int) -> np.random.Generator:
    return np.random.default_rng(np.random.SeedSequence(entropy, spawn_key=key))


def project_simplex(x: np.ndarray) -> np.ndarray:
    """Euclidean projection of each row onto the probability simplex (Duchi et al. 2008).

    Args:
        x: shape (M, N).

    Returns:
        shape (M, N), rows non-negative and summing to 1; the closest such point in L2.
    """
    m, n = x.shape
    u = -np.sort(-x, axis=1)
    css = np.cumsum(u, axis=1) - 1.0
    ks = np.arange(1, n + 1)
    rho = np.count_nonzero(u - css / ks > 0, axis=1)  # >= 1 always: u_1 - (u_1 - 1) = 1 > 0
    tau = css[np.arange(m), rho - 1] / rho
    return np.maximum(x - tau[:, None], 0.0)


def weighted_quantiles(x: np.ndarray, w: np.ndarray, qs: Sequence[float]) -> np.ndarray:
    """Per-dimension inverse-CDF quantiles: the smallest x_i with F(x_i) >= q.

    Args:
        x: shape (M, N) values; w: shape (M,) normalised weights; qs: Q levels in [0, 1].

    Returns:
        shape (Q, N).
    """
    order = np.argsort(x, axis=0, kind="stable")
    xs = np.take_along_axis(x, order, axis=0)
    cw = np.cumsum(w[order], axis=0)
    out = np.empty((len(qs), x.shape[1]))
    for j in range(x.shape[1]):
        # The tolerance keeps q = 0.5 on an exact 0.5 cumulative weight despite rounding.
        idx = np.searchsorted(cw[:, j], np.asarray(qs) - 1e-12, side="left")
        out[:, j] = xs[np.minimum(idx, len(w) - 1), j]
    return out


@njit(cache=True)
def particle_summary(x, w, qs, out):
    """``out ((2 + Q) N [+ 1],) = [mean (N), std (N), q_1 (N), ..., q_Q (N) [, ESS / M]]`` of particles ``x (M, N)``,
    weights ``w (M,)``; the statistics rounded to float32 (the features' precision), the ESS fraction
    ``1 / (M Σ w²)`` unrounded when ``out`` has the extra slot.

    The same statistics as :meth:`ParticleBelief.mean`, :meth:`~ParticleBelief.var` and
    :func:`weighted_quantiles` (the first cumulative weight >= q - 1e-12 in sorted order), compiled: a belief's
    features are asked once per guided decision, and numpy's per-call overhead made them 0.2 ms of it.
    A quantile does not depend on how ties are ordered (the cumulative weight at either end of a run of
    equal values is the same), so a column sorted by the previous column's order reversed, as θ_2 = 1 - θ_1
    on a 2-simplex is, reuses that order instead of sorting again (a sort of 200 particles is ~5 µs);
    with no quantile levels (Q = 0) nothing is sorted.
    """
    M, N = x.shape
    Q = qs.shape[0]
    cw = np.empty(M)
    order = np.empty(M, dtype=np.int64)
    rev = np.empty(M, dtype=np.int64)
    for j in range(N):
        m = 0.0
        for i in range(M):
            m += w[i] * x[i, j]
        v = 0.0
        for i in range(M):
            d = x[i, j] - m
            v += w[i] * d * d
        out[j], out[N + j] = np.float32(m), np.float32(math.sqrt(max(v, 0.0)))
        if Q == 0:  # moments only: no sort
            continue
        reuse = j > 0
        if reuse:
            for r in range(M):
                rev[r] = order[M - 1 - r]
            for r in range(1, M):
                if x[rev[r], j] < x[rev[r - 1], j]:
                    reuse = False
                    break
        if reuse:
            order[:] = rev
        else:
            order[:] = np.argsort(x[:, j])
        c = 0.0
        for r in range(M):
            c += w[order[r]]
            cw[r] = c
        for q in range(Q):
            idx = min(np.searchsorted(cw, qs[q] - 1e-12), M - 1)
            out[(2 + q) * N + j] = np.float32(x[order[idx], j])
    if out.shape[0] > (2 + Q) * N:
        s2 = 0.0
        for i in range(M):
            s2 += w[i] * w[i]
        out[(2 + Q) * N] = 1.0 / (s2 * M)


#: the quantile levels as arrays, per tuple of levels (a feature call is ~10 µs; converting them was ~1 µs of it)
_QUANTILE_ARRAYS: dict = {}


def quantile_levels(qs: Sequence[float]) -> np.ndarray:
    """The levels ``qs`` as the float64 array :func:`particle_summary` takes, shape (Q,), memoised (read-only use)."""
    key = tuple(qs)
    qa = _QUANTILE_ARRAYS.get(key)
    if qa is None:
        qa = _QUANTILE_ARRAYS[key] = np.asarray(key, dtype=np.float64)
    return qa


class ParticleBelief:
    """Base of the particle beliefs: shared state and statistics (``isinstance`` tells a particle belief)."""

    __slots__ = (
        "_cum",
        "_entropy",
        "_logw",
        "_t",
        "_thetas",
        "_w",
        "backend",
        "deprivations",
        "likelihood",
        "log_evidence",
        "on_deprivation",
        "prior_sampler",
        "reinvigorations",
    )

    def __init__(
        self,
        likelihood: Likelihood,
        particles: np.ndarray | None = None,
        *,
        prior_sampler: PriorSampler | None = None,
        num_particles: int | None = None,
        seed: int | np.random.Generator | np.random.SeedSequence | None = None,
        on_deprivation: str = "raise",
        backend: str = "compiled",
    ):
        if backend not in BACKENDS:
            raise ValueError(f"backend must be one of {BACKENDS}, got {backend!r}")
        self.backend = backend
        if on_deprivation not in _DEPRIVATION:
            raise ValueError(f"on_deprivation must be one of {_DEPRIVATION}, got {on_deprivation!r}")
        if on_deprivation == "reinvigorate" and prior_sampler is None:
            raise ValueError("on_deprivation='reinvigorate' needs a prior_sampler to redraw from")
        self._entropy = _entropy_of(seed)
        if on_deprivation == "reinvigorate":
            self._need_seed("reinvigoration (it redraws from the prior)")
        if particles is None:
            if prior_sampler is None or num_particles is None:
                raise ValueError("give particles (M, N), or prior_sampler with num_particles")
            self._need_seed("drawing the initial particles")
            particles = prior_sampler(_stream(self._entropy, 1), int(num_particles))
        thetas = np.array(particles, dtype=float)
        if thetas.ndim == 1:
            thetas = thetas[:, None]
        if thetas.ndim != 2 or thetas.shape[0] == 0 or not np.all(np.isfinite(thetas)):
            raise ValueError(f"particles must be a finite (M, N) array, got shape {thetas.shape}")
        thetas.setflags(write=False)
        self._thetas, self.likelihood, self.prior_sampler = thetas, likelihood, prior_sampler
        self.on_deprivation = on_deprivation
        m = thetas.shape[0]
        self._set_logw(np.full(m, -math.log(m)))
        self.log_evidence, self.reinvigorations, self.deprivations, self._t = 0.0, 0, 0, 0

    def _need_seed(self, why: str) -> None:
        if self._entropy is None:
            raise ValueError(f"{type(self).__name__} needs a seed for {why}")

    def _set_logw(self, logw: np.ndarray) -> None:
        w = np.exp(logw)
        w /= w.sum()
        logw.setflags(write=False)
        w.setflags(write=False)
        self._logw, self._w, self._cum = logw, w, None

    def _child(
        self, thetas: np.ndarray, logw: np.ndarray, d_evidence: float, reinvig: int, deprived: int | None = None
    ):
        new = object.__new__(type(self))
        for name in self._all_slots():
            setattr(new, name, getattr(self, name))
        if thetas is not self._thetas:
            thetas.setflags(write=False)
        new._thetas = thetas
        new._set_logw(logw)
        new.log_evidence = self.log_evidence + d_evidence
        new.reinvigorations = self.reinvigorations + reinvig
        new.deprivations = self.deprivations + (reinvig if deprived is None else deprived)
        new._t = self._t + 1
        return new

    def _all_slots(self):
        for cls in type(self).__mro__:
            yield from getattr(cls, "__slots__", ())

    def _likelihood(self, s, a, s2, o, thetas: np.ndarray) -> np.ndarray:
        lik = np.asarray(self.likelihood(s, a, s2, o, thetas), dtype=float)
        if lik.shape != (thetas.shape[0],):
            raise ModelError(
                f"likelihood for s={s!r}, a={a!r}, s2={s2!r} returned shape {lik.shape}, expected ({thetas.shape[0]},)"
            )
        if np.any(lik < 0) or not np.all(np.isfinite(lik)):
            bad = lik[(lik < 0) | ~np.isfinite(lik)][0]
            raise ModelError(
                f"likelihood for s={s!r}, a={a!r}, s2={s2!r} gave {bad!r}; probabilities must be finite and >= 0"
            )
        return lik

    def _weigh(self, s, a, s2, o, thetas, rng):
        """Reweight ``thetas``; returns (thetas, normalised logw, d log_evidence, reinvigorated).

        On deprivation with ``on_deprivation='keep'`` it returns the weights unchanged, d
        log_evidence 0 and ``-1`` as the flag (the caller counts a deprivation, no reinvigoration).
        """
        lik = self._likelihood(s, a, s2, o, thetas)
        if self.backend == "compiled":  # particle_kernels.py: the same sums without numpy's per-call overhead
            logw = np.empty(len(lik))
            z = reweigh(self._logw, lik, logw)
            if z > -np.inf:
                return thetas, logw, float(z), 0
        else:
            with np.errstate(divide="ignore"):
                logw = self._logw + np.log(lik)
            z = logsumexp(logw)
            if z > -np.inf:
                return thetas, logw - z, float(z), 0
        obs = (s2, o) if o is not None else s2
        if self.on_deprivation == "raise":
            raise ImpossibleObservation(
                self, s, a, obs, "every particle has zero likelihood (particle deprivation; on_deprivation='raise')"
            )
        if self.on_deprivation == "keep":
            # The seed's BAMCP-G has no recovery: the M fixed samples stay, and an observation
            # none of them can explain is skipped (weights as before it), so planning goes on with
            # the last informative belief.  log_evidence is left unchanged (the true value is -inf).
            return thetas, self._logw.copy(), 0.0, -1
        m = thetas.shape[0]
        fresh = np.array(self.prior_sampler(rng, m), dtype=float).reshape(m, -1)
        lik = self._likelihood(s, a, s2, o, fresh)
        if lik.sum() > 0:
            # The fresh draws' mean likelihood is a Monte-Carlo prior-predictive estimate.
            with np.errstate(divide="ignore"):
                logw = np.log(lik / lik.sum())
            return fresh, logw, math.log(lik.mean()), 1
        # Nothing supports the outcome: keep uniform weights and charge a crude 1/M bound.
        return fresh, np.full(m, -math.log(m)), -math.log(m), 1

    # -- statistics -------------------------------------------------------------------------

    @property
    def particles(self) -> np.ndarray:
        """The samples θ_m, shape (M, N), read-only."""
        return self._thetas

    @property
    def weights(self) -> np.ndarray:
        """The normalised weights, shape (M,), read-only."""
        return self._w

    @property
    def log_weights(self) -> np.ndarray:
        """The normalised log-weights, shape (M,) (``-inf`` for a dead particle)."""
        return self._logw

    @property
    def ess(self) -> float:
        """Effective sample size 1 / Σ w_m², in [1, M]."""
        return float(1.0 / np.sum(self._w**2))

    @property
    def num_particles(self) -> int:
        return self._thetas.shape[0]

    def mean(self) -> np.ndarray:
        """Weighted mean of θ, shape (N,)."""
        return self._w @ self._thetas

    def var(self) -> np.ndarray:
        """Weighted (population) variance per dimension, shape (N,)."""
        return self._w @ (self._thetas - self.mean()) ** 2

    def cov(self) -> np.ndarray:
        """Weighted (population) covariance, shape (N, N)."""
        d = self._thetas - self.mean()
        return (d * self._w[:, None]).T @ d

    def sample(self, rng: np.random.Generator, n: int | None = None) -> np.ndarray:
        """Draw θ by weight: shape (N,) if ``n is None`` else (n, N) (copies, writable)."""
        if self._cum is None:
            # Cached because BAMCP root sampling calls sample() once per simulation.
            cum = np.cumsum(self._w)
            cum[-1] = 1.0
            self._cum = cum
        idx = np.searchsorted(self._cum, rng.random(1 if n is None else n), side="right")
        out = self._thetas[idx]
        return out[0] if n is None else out

    def lower_root(self) -> MixtureTable:
        """The particles as a mixture of point masses, for root draws inside the compiled search
        (hybridsa/beliefs/mixture_table.py)."""
        return particle_table(self._thetas, self._w)

    def features(self, spec: Sequence[float] | dict | None = None, ess: bool = False) -> np.ndarray:
        """Weighted mean, std and quantiles per dimension, flattened.

        Args:
            spec: the quantile levels (a sequence, or a mapping with key ``"quantiles"``);
                default ``(0.1, 0.5, 0.9)``.
            ess: also append the effective sample size as a fraction of M (the net's feature layout,
                hybridsa/learn/features.py), in the same compiled pass.

        Returns:
            shape ((2 + Q) * N,) float32: ``[mean (N), std (N), q_1 (N), ..., q_Q (N)]``; with ``ess``,
            shape ((2 + Q) * N + 1,) float64: those float32 values, then ``ess / M`` unrounded.
        """
        qs = DEFAULT_QUANTILES if spec is None else (spec["quantiles"] if hasattr(spec, "keys") else spec)
        qa = quantile_levels(qs)
        x = self._thetas
        n = (2 + len(qa)) * x.shape[1]
        out = np.empty(n + 1 if ess else n)
        particle_summary(x if x.dtype == np.float64 else x.astype(np.float64), self._w, qa, out)
        return out if ess else out.astype(np.float32)

    def __repr__(self) -> str:
        m, n = self._thetas.shape
        return (
            f"{type(self).__name__}(M={m}, N={n}, ess={self.ess:.1f}, mean={np.array2string(self.mean(), precision=3)})"
        )


class WeightedParticles(ParticleBelief):
    """BAMCP-G belief: fixed samples θ_m, weights updated by Bayes' rule (seed Ch.5 eq. 2).

    Args:
        likelihood: ``likelihood(s, a, s2, o, thetas (M, N)) -> (M,)`` probabilities.
        particles: the samples, shape (M, N) (or (M,) for N = 1); or None to draw them.
        prior_sampler: ``prior_sampler(rng, M) -> (M, N)``; needed to draw the particles or to
            reinvigorate.
        num_particles: M, when drawing from ``prior_sampler``.
        seed: int, Generator or SeedSequence; needed to draw particles or to reinvigorate.
        on_deprivation: what to do when every weight becomes 0.  Default ``'raise'``: raise
            ImpossibleObservation.  ``'keep'`` (the seed's BAMCP-G: M prior draws fixed for the
            whole run, no reinvigoration): skip the observation, keeping the weights it had
            before, so the run goes on.  ``'reinvigorate'``: redraw M particles from the prior,
            weighted by the current likelihood (uniform if that is 0 everywhere).
        backend: ``'compiled'`` (default: hybridsa/beliefs/particle_kernels.py) or ``'python'`` (the numpy
            reference); both give the same posterior from the same seed.

    Counters (carried along updates, for the results): ``deprivations`` -- updates where every
    particle had zero likelihood (any mode but 'raise'); ``reinvigorations`` -- of those, the
    ones that redrew particles.

    ``update`` returns a new belief sharing the same read-only sample array (unless it
    reinvigorated).
    """

    __slots__ = ()

    def update(self, s, a: int, s2, o=None) -> WeightedParticles:
        """Condition on ``(s, a, s2, o)``: ``w_m ∝ likelihood_m · w_m``."""
        rng = _stream(self._entropy, 0, self._t) if self._entropy is not None else None
        thetas, logw, dz, re = self._weigh(s, a, s2, o, self._thetas, rng)
        return self._child(thetas, logw, dz, max(re, 0), deprived=int(re != 0))


class ParticleFilter(ParticleBelief):
    """BAMCP-PF belief: weight, resample (systematic), jitter and project (seed Ch.5, Ch.6).

    Args:
        likelihood, particles, prior_sampler, num_particles: as for :class:`WeightedParticles`.
        seed: int, Generator or SeedSequence (required: resampling and jitter are random).
        resample_threshold: resample when ESS < threshold · M; None (default) resamples after
            every update, as the seed does.
        jitter_var: σ² of the Gaussian jitter added after resampling; 0 disables.  The seed
            writes the jitter as "N(0, 0.01)" without saying whether 0.01 is a variance or a
            deviation; ``jitter`` + ``jitter_scale`` make the choice explicit instead.
        jitter: the seed's jitter number (e.g. 0.01), read as ``jitter_scale`` says; overrides
            ``jitter_var`` when given.
        jitter_scale: ``'var'`` (``jitter`` is σ², the usual N(μ, σ²) reading: σ = 0.1 for 0.01)
            or ``'std'`` (``jitter`` is σ: σ = 0.01).  The resulting σ is ``jitter_std``.
        domain: ``'box'`` clips to [0, 1]^N; ``'simplex'`` applies the Euclidean projection onto
            the simplex (:func:`project_simplex`), not clip+renormalise, so a jittered point
            moves to the nearest valid θ; None leaves θ unconstrained.
        transition_sampler: ``f(thetas (M, N), s, a, rng) -> (M, N)`` for a drifting θ, or None.
        drift: ``'before'`` (default) moves θ before weighting, so the likelihood sees θ_{t+1};
            ``'after'`` weights with θ_t and drifts afterwards (the order of Ch.6 Algorithm 1).
        on_deprivation: ``'raise'`` (default) or ``'reinvigorate'`` as for WeightedParticles.
        backend: as for WeightedParticles.
    """

    __slots__ = ("domain", "drift", "jitter_scale", "jitter_var", "resample_threshold", "transition_sampler")

    def __init__(
        self,
        likelihood: Likelihood,
        particles: np.ndarray | None = None,
        *,
        prior_sampler: PriorSampler | None = None,
        num_particles: int | None = None,
        seed: int | np.random.Generator | np.random.SeedSequence | None = None,
        resample_threshold: float | None = None,
        jitter_var: float = 0.01,
        domain: str | None = "box",
        transition_sampler: TransitionSampler | None = None,
        drift: str = "before",
        on_deprivation: str = "raise",
        jitter: float | None = None,
        jitter_scale: str = "var",
        backend: str = "compiled",
    ):
        if seed is None:
            raise ValueError("ParticleFilter needs a seed: its update resamples and jitters")
        if jitter_scale not in _JITTER_SCALES:
            raise ValueError(f"jitter_scale must be one of {_JITTER_SCALES}, got {jitter_scale!r}")
        if jitter is not None:
            if not (math.isfinite(jitter) and jitter >= 0):
                raise ValueError(f"jitter must be finite and >= 0, got {jitter}")
            jitter_var = jitter if jitter_scale == "var" else jitter**2
        if domain not in ("box", "simplex", None):
            raise ValueError(f"domain must be 'box', 'simplex' or None, got {domain!r}")
        if drift not in ("before", "after"):
            raise ValueError(f"drift must be 'before' or 'after', got {drift!r}")
        if jitter_var < 0:
            raise ValueError(f"jitter_var must be >= 0, got {jitter_var}")
        if resample_threshold is not None and not 0 < resample_threshold <= 1:
            raise ValueError(f"resample_threshold must be in (0, 1] or None, got {resample_threshold}")
        super().__init__(
            likelihood,
            particles,
            prior_sampler=prior_sampler,
            num_particles=num_particles,
            seed=seed,
            on_deprivation=on_deprivation,
            backend=backend,
        )
        self.resample_threshold, self.jitter_var, self.domain = resample_threshold, jitter_var, domain
        self.jitter_scale = jitter_scale
        self.transition_sampler, self.drift = transition_sampler, drift

    @property
    def jitter_std(self) -> float:
        """σ of the jitter actually added (``sqrt(jitter_var)``)."""
        return math.sqrt(self.jitter_var)

    def _drift(self, thetas, s, a, rng):
        # A copy, so that freezing it below never freezes an array the caller still owns.
        out = np.array(self.transition_sampler(thetas, s, a, rng), dtype=float)
        if out.shape != thetas.shape:
            raise ModelError(
                f"transition_sampler for s={s!r}, a={a!r} returned shape {out.shape}, expected {thetas.shape}"
            )
        return out

    def project(self, thetas: np.ndarray) -> np.ndarray:
        """Map (M, N) points into the domain (clip on the box, L2 projection on the simplex)."""
        if self.domain == "box":
            return np.clip(thetas, 0.0, 1.0)
        if self.domain == "simplex":
            return project_simplex(thetas)
        return thetas

    def update(self, s, a: int, s2, o=None) -> ParticleFilter:
        """Drift (optional), weight, then resample + jitter + project when ESS is low."""
        rng = _stream(self._entropy, 0, self._t)
        thetas = self._thetas
        if self.transition_sampler is not None and self.drift == "before":
            thetas = self._drift(thetas, s, a, rng)
        thetas, logw, dz, re = self._weigh(s, a, s2, o, thetas, rng)
        deprived, re = int(re != 0), max(re, 0)
        m = thetas.shape[0]
        w = np.exp(logw)
        ess = 1.0 / np.sum((w / w.sum()) ** 2)
        if self.resample_threshold is None or ess < self.resample_threshold * m:
            if self.backend == "compiled" and self.domain != "simplex":
                # particle_kernels.py: the same draws in the same order, clipped on the box
                thetas = resample_jitter(thetas, w, rng, math.sqrt(self.jitter_var), self.domain == "box")
            else:
                thetas = thetas[systematic_resample(w, rng)]
                if self.jitter_var > 0:
                    thetas = self.project(thetas + rng.normal(0.0, math.sqrt(self.jitter_var), thetas.shape))
            logw = np.full(m, -math.log(m))
        if self.transition_sampler is not None and self.drift == "after":
            thetas = self._drift(thetas, s, a, rng)  # the sampler keeps θ in its own domain
        return self._child(thetas, logw, dz, re, deprived=deprived)


def systematic_resample(weights: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """Low-variance (systematic) resampling: one uniform offset, M evenly spaced pointers.

    Args:
        weights: shape (M,), non-negative, not all zero.
        rng: the random stream.

    Returns:
        shape (M,) int indices; particle m appears floor(M w_m) or ceil(M w_m) times.
    """
    m = len(weights)
    cum = np.cumsum(weights / np.sum(weights))
    cum[-1] = 1.0
    pointers = (rng.random() + np.arange(m)) / m
    return np.searchsorted(cum, pointers, side="right")
