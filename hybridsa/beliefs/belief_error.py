"""How far an approximate belief is from the exact posterior along the same observations (issue #17).

The reference is always the **uncapped** exact :class:`PolynomialBelief` (no degree reduction),
conditioned on the same history as the approximation -- not the previous step's reduced belief,
so the errors of successive reductions accumulate in what is measured, as they do in a run.

Measures (``p`` exact, ``q`` approximate):

* ``mean_error``: ``||E_q[θ] - E_p[θ]||_2`` (any belief with ``mean()``: polynomial or particles);
* ``tv``: total variation ``½ ∫ |p - q+|`` and ``kl``: ``KL(p || q+)``, by Gauss-Legendre quadrature
  (``q+``: the positive part of ``q``, renormalised -- what a sampler of a signed OLS density draws
  from); polynomial ``q`` only (NaN for particles, whose density is a sum of Diracs);
* ``l2``: ``||p - q||_{L2}`` of the densities, exact (Bernstein product integral); polynomial only.
"""

from __future__ import annotations

import math
from collections.abc import Iterable

import numpy as np

from hybridsa.beliefs.bernstein_ops import l2_distance, quadrature
from hybridsa.beliefs.polynomial import PolynomialBelief


def belief_error(approx, exact: PolynomialBelief) -> dict:
    """Errors of ``approx`` against ``exact`` (see the module docstring).

    Args:
        approx: a PolynomialBelief (reduced or not) or any belief with ``mean()`` (particles).
        exact: the uncapped exact PolynomialBelief of the same history.

    Returns:
        ``{"mean_error", "tv", "kl", "l2", "negative_mass"}`` (floats; NaN where undefined).

    Raises:
        ValueError: the two beliefs live on different domains or dimensions.
        TypeError: ``exact`` is not a PolynomialBelief.
    """
    if not isinstance(exact, PolynomialBelief):
        raise TypeError(f"the reference must be an exact PolynomialBelief, got {type(exact).__name__}")
    m_q, m_p = np.asarray(approx.mean(), dtype=float), exact.mean()
    if m_q.shape != m_p.shape:
        raise ValueError(f"beliefs over different dimensions: {m_q.shape} vs {m_p.shape}")
    out = {
        "mean_error": float(np.linalg.norm(m_q - m_p)),
        "tv": math.nan,
        "kl": math.nan,
        "l2": math.nan,
        "negative_mass": math.nan,
    }
    if not isinstance(approx, PolynomialBelief):
        return out
    if approx.domain != exact.domain or approx.dim != exact.dim:
        raise ValueError(f"beliefs on {approx.domain}/{approx.dim} and {exact.domain}/{exact.dim}")
    p, q = exact.density, approx.density
    # |p - q| has kinks where the densities cross, which Gauss rules integrate only to O(1/n²):
    # at least 144 nodes per axis (hint 64) keep the TV error near 1e-5 in 1-2 D.
    hint = int(max(np.max(p.degree), np.max(q.degree), 64))
    th, w = quadrature(p.domain, p.dim, hint)
    pv, qv = np.maximum(p(th), 0.0), q(th)
    qp = np.maximum(qv, 0.0)
    zp, zq, zneg = float(w @ pv), float(w @ qp), float(w @ np.maximum(-qv, 0.0))
    pn, qn = pv / zp, qp / max(zq, 1e-300)
    mask = pn > 0
    with np.errstate(divide="ignore"):
        kl = float(np.sum(w[mask] * pn[mask] * (np.log(pn[mask]) - np.log(np.maximum(qn[mask], 1e-300)))))
    out.update(
        tv=0.5 * float(w @ np.abs(pn - qn)),
        kl=max(kl, 0.0),
        l2=l2_distance(p, q),
        negative_mass=zneg / max(zq + zneg, 1e-300),
    )
    return out


def errors_along(history: Iterable, approx, exact: PolynomialBelief, every: int = 1) -> list[dict]:
    """Update ``approx`` and ``exact`` with the same transitions and measure after each ``every``-th.

    Args:
        history: ``(s, a, s2)`` transitions (a run's observations).
        approx, exact: beliefs bound to the same model (``exact`` without a degree cap).

    Returns:
        one :func:`belief_error` dict per measured step, with ``"step"`` (1-based) and the
        approximate belief's ``"degree"`` added.
    """
    if exact.degree_cap is not None or exact.reduce_every is not None:
        raise ValueError("the reference belief must be uncapped (degree_cap=None, reduce_every=None)")
    rows = []
    for k, (s, a, s2) in enumerate(history, start=1):
        approx, exact = approx.update(s, a, s2), exact.update(s, a, s2)
        if k % every == 0:
            r = belief_error(approx, exact)
            r["step"], r["degree"] = k, getattr(approx, "degree", None)
            rows.append(r)
    return rows
