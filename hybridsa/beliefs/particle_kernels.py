"""The particle beliefs' update, compiled: reweighting, systematic resampling, jitter and clipping.

:class:`~hybridsa.beliefs.particles.ParticleFilter` and :class:`~hybridsa.beliefs.particles.WeightedParticles` call
these on their default ``backend="compiled"``; ``backend="python"`` keeps the numpy/scipy code they replace (the
reference: tests/beliefs/test_particle_kernels.py holds the two to 1e-12 on the same streams).  Why: with 500
particles numpy's and scipy's per-call overheads (``logsumexp`` alone ~20 µs) were most of an update.

numba draws from a ``np.random.Generator`` exactly as numpy does (``random``, ``normal`` give the same numbers from
the same state), so both back ends consume the belief's stream alike.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True)
def reweigh(logw, lik, out):
    """``out = logw + log(lik)`` normalised in log space; returns the log normaliser (-inf if every ``lik`` is 0).

    Args:
        logw: (M,) normalised log weights; lik: (M,) likelihoods >= 0; out: (M,), written (unnormalised if -inf).
    """
    top = -np.inf
    for m in range(logw.shape[0]):
        v = logw[m] + math.log(lik[m]) if lik[m] > 0.0 else -np.inf
        out[m] = v
        top = max(top, v)
    if top == -np.inf:
        return top
    tot = 0.0
    for m in range(out.shape[0]):
        tot += math.exp(out[m] - top)
    z = top + math.log(tot)
    for m in range(out.shape[0]):
        out[m] -= z
    return z


@njit(cache=True)
def systematic_draw(w, k, u0):
    """Low-variance resampling: ``k`` indices (sorted, int64) into ``w`` (M,) (not all 0), from one uniform ``u0``.

    Index ``i`` appears ``floor(k w_i / Σw)`` or ``ceil(k w_i / Σw)`` times; pointer ``(u0 + i) / k`` takes the first
    cumulative weight above it (``searchsorted(side="right")``), the last index absorbing round-off.
    """
    tot = 0.0
    for i in range(w.shape[0]):
        tot += w[i]
    out = np.empty(k, dtype=np.int64)
    j, acc = 0, w[0] / tot
    last = w.shape[0] - 1
    for i in range(k):
        p = (u0 + i) / k
        while j < last and not p < acc:
            j += 1
            acc += w[j] / tot
        out[i] = j
    return out


@njit(cache=True)
def systematic_indices(w, rng):
    """Low-variance resampling of weights ``w`` (M,), not all 0: M sorted indices (M,) from one uniform of ``rng``."""
    return systematic_draw(w, w.shape[0], rng.random())


@njit(cache=True)
def resample_jitter(thetas, w, rng, sigma, clip):
    """Resample ``thetas`` (M, N) by ``w`` (M,), add ``N(0, sigma²)`` jitter (none when sigma is 0) and clip to
    [0, 1] when ``clip``; returns the new (M, N) array.  Draw order: the resampling uniform, then the M·N normals in
    C order (as ``rng.normal(0, sigma, (M, N))``)."""
    idx = systematic_indices(w, rng)
    m, n = thetas.shape
    out = np.empty((m, n))
    for i in range(m):
        for d in range(n):
            out[i, d] = thetas[idx[i], d]
    if sigma > 0.0:
        for i in range(m):
            for d in range(n):
                v = out[i, d] + rng.normal(0.0, sigma)
                if clip:
                    v = min(max(v, 0.0), 1.0)
                out[i, d] = v
    return out
