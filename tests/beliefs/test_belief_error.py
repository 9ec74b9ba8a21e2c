"""Scheduled degree reduction (seed eq. 5.6 every k steps) and errors against the uncapped posterior."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hybridsa.beliefs.belief_error import belief_error, errors_along
from hybridsa.beliefs.bernstein import BernsteinPoly
from hybridsa.beliefs.particles import WeightedParticles
from hybridsa.beliefs.polynomial import PolynomialBelief

HEADS, TAILS = BernsteinPoly([0.0, 1.0], "box", 1), BernsteinPoly([1.0, 0.0], "box", 1)


def coin_lik(s, a, s2, o):
    return HEADS if s2 == 1 else TAILS


def test_reduce_every_k_updates_to_the_target_degree():
    b = PolynomialBelief("box", 1, likelihood=coin_lik, reduce_every=3, reduce_to=2, reduce_method="ols")
    degs = []
    for k in range(7):
        b = b.update(0, 0, k % 2)
        degs.append(b.degree[0])
    # degree grows by one per update; updates 3 and 6 reduce 3 -> 2 and 5 -> 2
    assert degs == [1, 2, 2, 3, 4, 2, 3]
    assert b.num_updates == 7
    assert b.density.integral() == pytest.approx(1.0)


def test_reduce_every_nnls_alias_and_validation():
    b = PolynomialBelief("box", 1, likelihood=coin_lik, reduce_every=2, reduce_to=1, reduce_method="nnls")
    assert b.reduce_method == "positive"
    b = b.update(0, 0, 1).update(0, 0, 1)
    assert b.degree == (1,) and b.density.min_coeff() >= 0
    with pytest.raises(ValueError, match="target degree"):
        PolynomialBelief("box", 1, reduce_every=2)
    with pytest.raises(ValueError, match="positive int"):
        PolynomialBelief("box", 1, reduce_every=0, reduce_to=2)


def test_belief_error_hand_values_beta21_vs_uniform():
    p = PolynomialBelief("box", 1, density=BernsteinPoly([0.0, 2.0], "box", 1))  # 2θ = Beta(2, 1)
    q = PolynomialBelief("box", 1)
    e = belief_error(q, p)
    assert e["mean_error"] == pytest.approx(2 / 3 - 1 / 2)
    assert e["tv"] == pytest.approx(0.25, abs=1e-4)  # ½ ∫ |2θ - 1| (a kink: quadrature O(1/n²))
    assert e["kl"] == pytest.approx(math.log(2) - 0.5, abs=1e-6)  # ∫ 2θ log 2θ
    assert e["l2"] == pytest.approx(math.sqrt(1 / 3))
    assert e["negative_mass"] == 0.0
    zero = belief_error(p, p)
    assert zero["mean_error"] == zero["tv"] == zero["l2"] == 0.0 and zero["kl"] == pytest.approx(0.0, abs=1e-12)


def test_errors_along_history_grow_for_a_coarse_cap_and_vanish_uncapped():
    rng = np.random.default_rng(0)
    hist = [(0, 0, int(rng.random() < 0.3)) for _ in range(60)]
    exact = PolynomialBelief("box", 1, likelihood=coin_lik)
    ols = PolynomialBelief("box", 1, likelihood=coin_lik, reduce_every=5, reduce_to=4, reduce_method="ols")
    nnls = PolynomialBelief("box", 1, likelihood=coin_lik, degree_cap=4, reduce_method="positive")
    same = errors_along(hist, PolynomialBelief("box", 1, likelihood=coin_lik), exact, every=20)
    assert all(r["tv"] < 1e-9 and r["mean_error"] < 1e-12 for r in same)
    e_ols = errors_along(hist, ols, exact, every=20)
    e_nnls = errors_along(hist, nnls, exact, every=20)
    assert [r["step"] for r in e_ols] == [20, 40, 60]
    assert all(r["tv"] > 1e-3 for r in e_ols + e_nnls)  # a degree-4 belief cannot hold 60 flips
    with pytest.raises(ValueError, match="uncapped"):
        errors_along(hist, exact, nnls)


def test_belief_error_of_particles_is_mean_only():
    exact = PolynomialBelief("box", 1, likelihood=coin_lik).update(0, 0, 1)  # Beta(2, 1), mean 2/3
    parts = WeightedParticles(lambda s, a, s2, o, th: th[:, 0], np.array([[0.5], [1.0]])).update(0, 0, 1)
    e = belief_error(parts, exact)
    assert e["mean_error"] == pytest.approx(abs((0.5 * 0.5 + 1.0 * 1.0) / 1.5 - 2 / 3))
    assert math.isnan(e["tv"]) and math.isnan(e["kl"])
    with pytest.raises(TypeError):
        belief_error(exact, parts)
