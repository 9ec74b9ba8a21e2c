"""How exact polynomial beliefs and particle beliefs scale with the number N of latent parameters.

Two likelihood families over theta in [0,1]^N (uniform prior), simulated from a seeded true theta;
every belief sees the same observations:

* **separable** (seed Ch.5 Example 1): observation t is a joint outcome y in {0,1}^N with
  ``P(y | theta) = prod_i f_i(theta_i)``, ``f_i = c_i theta_i`` if ``y_i = 1`` else ``1 - c_i theta_i``,
  ``c_i = k/20``, k uniform in 4..20.  The exact belief is factored (one 1-D group per parameter).
* **coupled**: observation t is one bit on the edge ``(e, e+1)``, ``e = t mod (N-1)``, with
  ``P(y=1 | theta) = alpha theta_e + beta theta_{e+1}`` (alpha, beta = k/20, k in 2..10); N = 1 uses
  ``(alpha + beta) theta_1``.  Each likelihood is linear in two parameters at once, so the exact
  belief merges all parameters into one dense Bernstein tensor of size ``prod_i (deg_i + 1)``.
  Where that tensor would exceed ``--dense-limit`` coefficients at the last t, the belief runs
  with ``degree_cap=12`` and OLS reduction (the positive NNLS reduction solves a dense
  ``13^N x 13^N`` Kronecker system: infeasible from N = 4), and its error is what the cap costs.

References (the posterior mean, per seed and t):

* separable: exact rational arithmetic -- the 1-D posterior of theta_i is a product of integer
  linear factors ``k theta`` / ``20 - k theta``; the mean is ``sum a_j/(j+2) / sum a_j/(j+1)``
  with Python integers and Fractions.
* coupled: the posterior is a chain graphical model; the marginals come from sum-product over
  Gauss-Legendre nodes with ``q = max_deg/2 + 2`` nodes per axis, which integrates the
  polynomial posterior exactly, so only float64 rounding (log-domain, ~1e-13) remains.  This code
  path shares nothing with the Bernstein code (tests/benchmarks/test_belief_scaling.py checks it
  against the uncapped PolynomialBelief and mpmath quadrature).

Measured per (family, N, t):

* error: ``max_i |E[theta_i] - reference_i|`` after t observations (median over seeds);
* update time: wall time of ``belief.update`` summed over the first t observations ("time" in
  the speedup; ``ms/upd`` in the table is that sum / t);
* sample time: wall time of ``belief.sample(rng, 1000)`` on the belief after t observations.

Particles (WeightedParticles = BAMCP-G, ParticleFilter = BAMCP-PF with ESS-triggered resampling)
search M over a geometric grid for the smallest M whose median error over the seeds is at most
``max(polynomial error, 0.01)``.  One run of t_max updates serves every t (the checkpoints are
nested); an M stops early once more than half of the seeds miss every still-open target, and a
search stops after ``--search-budget`` seconds (marked ``budget`` / ``>M``).

Last line printed: ``speedup_at_N3=<particle time / polynomial time at equal error, separable,
t = 50>``, where particle time is that of the faster particle belief at its M*; when neither
reaches the target the largest M run is used and the value is a lower bound (the JSON says so).

    python benchmarks/belief_scaling.py --quick      # N = 1..4, t = 10, 50, 5 seeds (~2 min)
    python benchmarks/belief_scaling.py              # N = 1..6, t = 10, 50, 200, 20 seeds
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import tempfile
import time
from fractions import Fraction

import numpy as np
from scipy.special import logsumexp

from hybridsa.beliefs import BernsteinPoly, FactoredPoly, ParticleFilter, PolynomialBelief, WeightedParticles

DEN = 20  # coefficients are k / DEN, so the separable reference is exact integer arithmetic
SEP_K = (4, 20)
CPL_K = (2, 10)
FAMILIES = ("separable", "coupled")
CAP = 12


# ---------------------------------------------------------------------------- data
def simulate(family: str, n: int, seed: int, t_max: int) -> dict:
    """Seeded true theta (n,) and t_max observations of ``family`` (integer coefficients k)."""
    rng = np.random.default_rng([seed, FAMILIES.index(family), n])
    theta = rng.random(n)
    if family == "separable":
        k = rng.integers(SEP_K[0], SEP_K[1] + 1, size=(t_max, n))
        y = rng.random((t_max, n)) < k / DEN * theta
        return {"theta": theta, "k": k, "y": y}
    e = np.arange(t_max) % max(n - 1, 1)
    a, b = e, np.minimum(e + 1, n - 1)
    k = rng.integers(CPL_K[0], CPL_K[1] + 1, size=(t_max, 2))
    p = (k[:, 0] * theta[a] + k[:, 1] * theta[b]) / DEN
    return {"theta": theta, "k": k, "y": rng.random(t_max) < p, "a": a, "b": b}


def particle_likelihood(family: str, data: dict):
    """``likelihood(s, a, s2=t, o, thetas (M, N)) -> (M,)`` of observation t."""
    if family == "separable":
        v_all = data["k"] / DEN * np.where(data["y"], 1.0, -1.0)
        u_all = np.where(data["y"], 0.0, 1.0)

        def lik(s, a, t, o, th):
            return np.prod(th * v_all[t] + u_all[t], axis=1)  # f_i = u_i + v_i theta_i
        return lik
    al, be = data["k"][:, 0] / DEN, data["k"][:, 1] / DEN

    def lik(s, a, t, o, th):
        p = al[t] * th[:, data["a"][t]] + be[t] * th[:, data["b"][t]]
        return p if data["y"][t] else 1.0 - p
    return lik


def poly_likelihood(family: str, n: int, data: dict):
    """``likelihood(s, a, s2=t, o) -> FactoredPoly`` of observation t (Bernstein factors cached)."""
    cache: dict = {}

    def factor(key, make):
        if key not in cache:
            cache[key] = make()
        return cache[key]

    if family == "separable":
        def lik(s, a, t, o):
            fs = []
            for i in range(n):
                k, y = int(data["k"][t, i]), bool(data["y"][t, i])
                c = k / DEN
                fs.append(((i,), factor((k, y), lambda: BernsteinPoly([0.0, c] if y else [1.0, 1.0 - c]))))
            return FactoredPoly(fs, n)
        return lik

    def lik(s, a, t, o):
        ka, kb, y = int(data["k"][t, 0]), int(data["k"][t, 1]), bool(data["y"][t])
        if n == 1:
            c = (ka + kb) / DEN
            return FactoredPoly([((0,), factor((ka + kb, y), lambda: BernsteinPoly([0.0, c] if y else [1.0, 1.0 - c])))], 1)
        lin = factor((ka, kb, True), lambda: BernsteinPoly.linear(0.0, [ka / DEN, kb / DEN]))
        poly = lin if y else factor((ka, kb, False), lambda: 1.0 - lin)
        e = int(data["a"][t])
        return FactoredPoly([((e, e + 1), poly)], n)
    return lik


def degrees(family: str, n: int, data: dict, t: int) -> np.ndarray:
    """Per-parameter degree of the exact posterior after t observations, shape (n,)."""
    if family == "separable" or n == 1:
        return np.full(n, t)
    return np.bincount(np.concatenate([data["a"][:t], data["b"][:t]]), minlength=n)


# ---------------------------------------------------------------------------- references
def separable_reference(data: dict, checkpoints) -> np.ndarray:
    """Exact posterior means of the separable family, shape (len(checkpoints), N)."""
    t_max, n = data["k"].shape
    out = np.empty((len(checkpoints), n))
    lcm = math.lcm(*range(1, t_max + 3))
    for i in range(n):
        poly = [1]  # integer monomial coefficients of prod_j (k_j theta) or (DEN - k_j theta)
        for t in range(t_max):
            k = int(data["k"][t, i])
            poly = _times_linear(poly, 0, k) if data["y"][t, i] else _times_linear(poly, DEN, -k)
            if t + 1 in checkpoints:
                num = sum(c * (lcm // (j + 2)) for j, c in enumerate(poly))
                den = sum(c * (lcm // (j + 1)) for j, c in enumerate(poly))
                out[checkpoints.index(t + 1), i] = float(Fraction(num, den))
    return out


def _times_linear(poly: list[int], c0: int, c1: int) -> list[int]:
    """Coefficients of ``poly(theta) * (c0 + c1 theta)`` (exact integers)."""
    out = [0] * (len(poly) + 1)
    for j, c in enumerate(poly):
        out[j] += c0 * c
        out[j + 1] += c1 * c
    return out


def coupled_reference(data: dict, checkpoints) -> np.ndarray:
    """Posterior means of the coupled family by exact Gauss-Legendre sum-product on the chain."""
    n = len(data["theta"])
    out = np.empty((len(checkpoints), n))
    al, be = data["k"][:, 0] / DEN, data["k"][:, 1] / DEN
    for ci, t in enumerate(checkpoints):
        q = int(degrees("coupled", n, data, t).max()) // 2 + 2  # 2q-1 >= deg+1: exact
        x, w = np.polynomial.legendre.leggauss(q)
        x, logw = 0.5 * (x + 1.0), np.log(0.5 * w)
        y = data["y"][:t]
        if n == 1:
            p = (al[:t] + be[:t])[:, None] * x[None, :]
            logp = logw + np.where(y[:, None], np.log(p), np.log1p(-p)).sum(0)
            m = np.exp(logp - logp.max())
            out[ci] = (m @ x) / m.sum()
            continue
        pots = np.zeros((n - 1, q, q))  # log potential of edge e on (x_e, x_{e+1})
        for j in range(t):
            p = al[j] * x[:, None] + be[j] * x[None, :]
            pots[data["a"][j]] += np.log(p) if y[j] else np.log1p(-p)
        fwd, bwd = [np.zeros(q)], [np.zeros(q)]
        for e in range(n - 1):  # messages carry the node weights of the variable they leave
            fwd.append(logsumexp((logw + fwd[-1])[:, None] + pots[e], axis=0))
            bwd.append(logsumexp((logw + bwd[-1])[None, :] + pots[n - 2 - e], axis=1))
        bwd = bwd[::-1]
        for i in range(n):
            lm = logw + fwd[i] + bwd[i]
            m = np.exp(lm - lm.max())
            out[ci, i] = (m @ x) / m.sum()
    return out


def reference(family: str, data: dict, checkpoints) -> np.ndarray:
    return separable_reference(data, checkpoints) if family == "separable" else coupled_reference(data, checkpoints)
