"""Regressions found by benchmarks/speed/belief_scaling.py (dense coupled beliefs with a degree cap)."""

from __future__ import annotations

import numpy as np
import pytest

from hybridsa.beliefs import BernsteinPoly, FactoredPoly, PolynomialBelief, polynomial
from hybridsa.beliefs.bernstein_ops import quadrature


@pytest.mark.parametrize("dim", [5, 6])
def test_quadrature_respects_max_points(dim):
    # The per-axis floor of 16 nodes used to override max_points from dim 5 on: 16^6 = 16.7M
    # nodes for a 6-D KL, which made one capped 6-D update run for hours.
    th, w = quadrature("box", dim, degree_hint=12)
    assert len(th) <= 200_000
    assert w.sum() == pytest.approx(1.0, rel=1e-12)
    # Gauss-Legendre with k nodes per axis integrates degree 2k-1 exactly: x1^2 x2^2 ... here.
    assert w @ np.prod(th**2, axis=1) == pytest.approx(3.0**-dim, rel=1e-10)


def test_automatic_cap_reduction_skips_the_quadrature_diagnostics(monkeypatch):
    # A 4-D dense belief at the cap: the update's automatic reduction used to compute the full
    # ReductionReport (KL by 200k-point quadrature, L2 by squaring the density), about 1000x the
    # cost of the update itself.  Automatic reductions now skip those diagnostics.
    lik = FactoredPoly([((1, 2), BernsteinPoly.linear(0.0, [0.4, 0.5]))], 4)
    b = PolynomialBelief("box", 4, groups=[(i,) for i in range(4)], degree_cap=3, reduce_method="ols")
    for _ in range(3):
        b = b.condition(lik)
    assert b.degree == (0, 3, 3, 0)

    def forbidden(*args, **kwargs):
        raise AssertionError("automatic reduction ran the KL quadrature")

    monkeypatch.setattr(polynomial, "kl_divergence", forbidden)
    capped = b.condition(lik)
    assert capped.degree == (0, 3, 3, 0)
    rep = capped.last_reduction
    assert rep is not None and rep.method == "ols" and np.isnan(rep.kl_error) and np.isnan(rep.l2_error)
    # Same projection as an explicit reduction of the uncapped product, which still reports.
    monkeypatch.undo()
    exact = PolynomialBelief("box", 4, groups=[(i,) for i in range(4)])
    for _ in range(4):
        exact = exact.condition(lik)
    explicit, full = exact.reduce_degree(3, "ols")
    np.testing.assert_allclose(capped.mean(), explicit.mean(), atol=1e-12)
    assert np.isfinite(full.kl_error) and full.kl_error > 0 and full.l2_error > 0
