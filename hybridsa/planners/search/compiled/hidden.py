"""Hidden dynamics beyond a lowered row, in the kernel (seed Ch.6): a drifting θ and a level drawn from θ.

Both run after a step's outcome is sampled, and only for models that ask for them (hybridsa/models/lowered.py):

* :func:`drift_theta` (cont-MOMDP, eq. 4-6): θ moves on the simplex;
* :func:`draw_level` (BA-MOMDP, eq. 11): the level ``x' ~ θ[base : base + X]``, a row of the
  root-sampled level dynamics λ.

Drift.  After a human action's step, ``θ' = clip(θ + μ[s, a] + ε, 0, 1) / sum`` with ``ε`` zero-sum Gaussian
noise whose every component has variance σ² (:class:`hybridsa.models.cont_momdp.ContMOMDP`):

* K = 2: ``ε = (-d, d)`` with ``d ~ N(0, σ²)``; the clipped pair still sums to 1, so
  ``θ' = (1 - t, t)`` with ``t = clip(θ_1 + μ_1 + d, 0, 1)`` (``ContMOMDP.drift``'s K = 2 path);
* K > 2: ``ε = noise · (z - z̄)`` with ``z ~ N(0, I_K)`` and ``noise = σ √(K / (K - 1))``.

θ is updated in place (the kernel's per-simulation copy of the root sample); ``z`` is a scratch
buffer of length K.  Normals come from the kernel's stream (hybridsa/planners/search/compiled/rng.py).
"""

from __future__ import annotations

from numba import njit

from hybridsa.planners.search.compiled.rng import normal, uniform


@njit(cache=True, inline="always")
def drift_theta(theta, mu, noise, z, rng):
    """Drift ``theta`` (K,) in place by the mean ``mu`` (K,) and noise scale ``noise`` (see module)."""
    K = theta.shape[0]
    if K == 2:
        t = theta[1] + mu[1]
        if noise > 0.0:
            t += noise * normal(rng)
        t = 0.0 if t < 0.0 else (min(t, 1.0))
        theta[0] = 1.0 - t
        theta[1] = t
        return
    zbar = 0.0
    for i in range(K):
        z[i] = normal(rng) if noise > 0.0 else 0.0
        zbar += z[i]
    zbar /= K
    tot = 0.0
    for i in range(K):
        y = theta[i] + mu[i] + noise * (z[i] - zbar)
        y = 0.0 if y < 0.0 else (min(y, 1.0))
        theta[i] = y
        tot += y
    for i in range(K):
        theta[i] /= tot


@njit(cache=True, inline="always")
def draw_level(theta, base, X, rng):
    """``x' ~ Categorical(theta[base : base + X])`` (a λ row), as ``BAMOMDPSample.advance`` draws it.

    The first ``j`` whose cumulative exceeds a uniform; the last level absorbs round-off.
    """
    u = uniform(rng)
    acc = 0.0
    for j in range(X - 1):
        acc += theta[base + j]
        if u < acc:
            return j
    return X - 1
