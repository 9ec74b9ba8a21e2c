"""Samplers for Bernstein densities: exact mixture draws, CDF inversion, Metropolis-Hastings.

A density with non-negative Bernstein coefficients is a mixture of Beta products (box) or
Dirichlets (simplex) with weights ``c * basis_integral``: pick a component, draw it (vectorised).
:class:`~hybridsa.beliefs.polynomial.PolynomialBelief` chooses among these (see its docstring);
the functions here do not log or choose, they only draw.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np

from hybridsa.beliefs.bernstein import BernsteinPoly

log = logging.getLogger(__name__)
SAMPLING_METHODS = ("auto", "mixture", "elevated-mixture", "cdf-inversion", "mcmc")


@dataclass(frozen=True)
class SamplerSettings:
    """How :meth:`PolynomialBelief.sample` proceeds when coefficients are signed.

    Attributes:
        method: ``'auto'`` (mixture -> elevated-mixture -> cdf-inversion (1-D) -> mcmc) or one
            method forced (``'mixture'`` raises on signed coefficients).
        max_elevation_steps: degree-doubling steps tried before giving up on elevation.
        max_elevated_degree: never elevate beyond this per-axis degree.
        cdf_inversion_1d: allow CDF inversion for 1-D groups (the seed's low-dimension sampler).
        mcmc_burn_in: discarded steps per chain.
        mcmc_thin: keep every ``mcmc_thin``-th state.
        mcmc_chains: parallel chains (vectorised).
        mcmc_proposal: ``'envelope'`` (independence proposal from the mixture with weights
            ``|c_k|``, which dominates ``|p|``) or ``'uniform'`` (seed Algorithm 1).
    """

    method: str = "auto"
    max_elevation_steps: int = 3
    max_elevated_degree: int = 256
    cdf_inversion_1d: bool = True
    mcmc_burn_in: int = 500
    mcmc_thin: int = 5
    mcmc_chains: int = 64
    mcmc_proposal: str = "envelope"

    def __post_init__(self):
        if self.method not in SAMPLING_METHODS:
            raise ValueError(f"SamplerSettings.method must be one of {SAMPLING_METHODS}, got {self.method!r}")
        if self.mcmc_proposal not in ("envelope", "uniform"):
            raise ValueError(
                f"SamplerSettings.mcmc_proposal must be 'envelope' or 'uniform', got {self.mcmc_proposal!r}"
            )


def _component_params(p: BernsteinPoly, flat_idx: np.ndarray) -> np.ndarray:
    """Multi-indices (n, axes) of the chosen mixture components."""
    if p.domain == "box":
        return np.stack(np.unravel_index(flat_idx, p.coeffs.shape), axis=1)
    return np.argwhere(p.valid_mask())[flat_idx]


def _draw_components(p: BernsteinPoly, k: np.ndarray, rng) -> np.ndarray:
    """Draw from Beta products (box) / Dirichlets (simplex) with indices k, vectorised."""
    if p.domain == "box":
        deg = np.array(p.degree)
        return rng.beta(k + 1.0, deg[None, :] - k + 1.0)
    full = np.concatenate([k, p.degree - k.sum(1, keepdims=True)], axis=1) + 1.0
    g = rng.standard_gamma(full)
    return g / g.sum(1, keepdims=True)


def _weights_flat(p: BernsteinPoly, absolute: bool = False) -> np.ndarray:
    w = p.coeffs.ravel() if p.domain == "box" else p.coeffs[p.valid_mask()]
    return np.abs(w) if absolute else w


def mixture_draw(p: BernsteinPoly, rng, n: int, absolute: bool = False) -> np.ndarray:
    cw = np.cumsum(_weights_flat(p, absolute))
    idx = np.minimum(np.searchsorted(cw, rng.random(n) * cw[-1], side="right"), len(cw) - 1)
    return _draw_components(p, _component_params(p, idx), rng)


def cdf_draw(p: BernsteinPoly, rng, n: int) -> np.ndarray:
    """Exact CDF inversion of a 1-D density proven >= 0: grid bracket, then safeguarded Newton."""
    c = np.concatenate([[0.0], np.cumsum(p.coeffs.ravel())])
    cdf = BernsteinPoly(c / c[-1], "box", 1)
    grid = np.linspace(0.0, 1.0, max(1025, 8 * c.size))
    fg = np.maximum.accumulate(cdf(grid[:, None]))
    u = rng.random(n)
    j = np.clip(np.searchsorted(fg, u, side="right") - 1, 0, len(grid) - 2)
    lo, hi = grid[j], grid[j + 1]
    span = np.maximum(fg[j + 1] - fg[j], 1e-300)
    x = lo + (u - fg[j]) / span * (hi - lo)
    dens = p / p.integral()
    for _ in range(4):
        f = cdf(x[:, None]) - u
        d = dens(x[:, None])
        step = np.where(d > 0, f / np.where(d > 0, d, 1.0), 0.0)
        x = np.clip(x - step, lo, hi)
    return x[:, None]


def mcmc_draw(p: BernsteinPoly, rng, n: int, st: SamplerSettings) -> np.ndarray:
    """Independence Metropolis-Hastings on ``max(p, 0)`` (seed Ch.5 Algorithm 1), vectorised.

    All proposals are drawn up front (they do not depend on the state), the target and
    proposal densities evaluated in one batch, then ``mcmc_chains`` chains run the accept/reject
    recursion with burn-in and thinning.
    """
    chains = max(1, min(n, st.mcmc_chains))
    per = -(-n // chains)
    steps = st.mcmc_burn_in + 1 + per * st.mcmc_thin
    total = chains * steps
    nax = p.dim
    if st.mcmc_proposal == "uniform":
        if p.domain == "box":
            y = rng.random((total, nax))
        else:
            g = rng.standard_exponential((total, nax))
            y = g / g.sum(1, keepdims=True)
        qy = np.ones(total)
    else:
        env = BernsteinPoly(np.abs(p.coeffs), p.domain, p.dim)
        y = mixture_draw(p, rng, total, absolute=True)
        qy = env(y)
    py = np.maximum(p(y), 0.0)
    y, py, qy = (a.reshape((steps, chains) + a.shape[1:]) for a in (y, py, qy))
    u = rng.random((steps, chains))
    x, px, qx = y[0].copy(), py[0].copy(), qy[0].copy()
    keep = np.empty((per, chains, y.shape[-1]))
    acc = 0
    for t in range(1, steps):
        # accept iff u * pi(x) q(y) <= pi(y) q(x); a state of zero target is always left.
        ok = (u[t] * px * qy[t] <= py[t] * qx) & ((py[t] > 0) | (px <= 0))
        x[ok], px[ok], qx[ok] = y[t][ok], py[t][ok], qy[t][ok]
        acc += int(ok.sum())
        r = t - st.mcmc_burn_in - 1
        if r >= 0 and (r + 1) % st.mcmc_thin == 0:
            keep[(r + 1) // st.mcmc_thin - 1] = x
    log.debug(
        "PolynomialBelief MCMC: %d chains x %d steps, acceptance %.3f",
        chains,
        steps,
        acc / max(1, (steps - 1) * chains),
    )
    return keep.reshape(-1, y.shape[-1])[:n]
