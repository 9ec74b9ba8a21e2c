"""Tests of benchmarks/speed/belief_scaling.py: its references are exact, its search and report are sound."""

from __future__ import annotations

import json

import mpmath
import numpy as np
import pytest

from hybridsa.beliefs import PolynomialBelief
from tests.eval_modules import load_benchmark

bs = load_benchmark("belief_scaling")


def test_separable_reference_by_hand():
    # theta ~ U[0,1], observations y=1 with c=1/2 then y=0 with c=1: posterior ∝ theta (1 - theta),
    # mean 1/2; after only the first, posterior ∝ theta, mean 2/3.
    data = {"theta": np.array([0.5]), "k": np.array([[10], [20]]), "y": np.array([[True], [False]])}
    np.testing.assert_allclose(bs.separable_reference(data, [1, 2]), [[2 / 3], [1 / 2]], atol=1e-15)


def test_separable_reference_matches_mpmath_quadrature():
    data = bs.simulate("separable", 2, seed=4, t_max=12)
    ref = bs.separable_reference(data, [12])[0]
    for i in range(2):

        def post(x, i=i):
            val = mpmath.mpf(1)
            for k, y in zip(data["k"][:, i], data["y"][:, i]):
                c = mpmath.mpf(int(k)) / bs.DEN
                val *= c * x if y else 1 - c * x
            return val

        with mpmath.workdps(30):
            mean = mpmath.quad(lambda x: x * post(x), [0, 1]) / mpmath.quad(post, [0, 1])
        assert ref[i] == pytest.approx(float(mean), abs=1e-14)


def test_coupled_reference_matches_mpmath_2d_quadrature():
    data = bs.simulate("coupled", 2, seed=1, t_max=6)
    ref = bs.coupled_reference(data, [6])[0]

    def post(x1, x2):
        val = mpmath.mpf(1)
        for (ka, kb), y in zip(data["k"], data["y"]):
            p = (ka * x1 + kb * x2) / mpmath.mpf(bs.DEN)
            val *= p if y else 1 - p
        return val

    with mpmath.workdps(20):
        z = mpmath.quad(post, [0, 1], [0, 1])
        m1 = mpmath.quad(lambda a, b: a * post(a, b), [0, 1], [0, 1]) / z
        m2 = mpmath.quad(lambda a, b: b * post(a, b), [0, 1], [0, 1]) / z
    np.testing.assert_allclose(ref, [float(m1), float(m2)], atol=1e-12)


@pytest.mark.parametrize("family,n", [("coupled", 3), ("coupled", 4), ("separable", 3)])
def test_references_match_the_uncapped_polynomial_belief(family, n):
    # Two independent code paths (Gauss sum-product / integer arithmetic vs Bernstein products).
    data = bs.simulate(family, n, seed=2, t_max=40)
    ref = bs.reference(family, data, [10, 40])
    b = PolynomialBelief("box", n, groups=[(i,) for i in range(n)], likelihood=bs.poly_likelihood(family, n, data))
    rows = bs.track(b, 40, [10, 40], ref, np.random.default_rng(0))
    assert rows[10]["err"] < 1e-12 and rows[40]["err"] < 1e-12
    assert rows[40]["degree"] == list(bs.degrees(family, n, data, 40))
    assert rows[40]["sampling"] == "mixture" and rows[40]["sample_s"] > 0


def test_particle_likelihoods_agree_with_the_polynomial_ones():
    rng = np.random.default_rng(0)
    th = rng.random((7, 3))
    for family in bs.FAMILIES:
        data = bs.simulate(family, 3, seed=0, t_max=5)
        plik, qlik = bs.particle_likelihood(family, data), bs.poly_likelihood(family, 3, data)
        for t in range(5):
            np.testing.assert_allclose(plik(0, 0, t, None, th), qlik(0, 0, t, None)(th), atol=1e-14)


def test_degree_cap_only_where_the_dense_size_demands_it():
    data = bs.simulate("coupled", 4, seed=0, t_max=200)
    b, info = bs.polynomial_belief("coupled", 4, data, 200, dense_limit=2_100_000)
    assert info["capped"] and b.degree_cap == 12 and info["dense_size_uncapped"] > 2_100_000
    _, info3 = bs.polynomial_belief("coupled", 3, bs.simulate("coupled", 3, 0, 200), 200, 2_100_000)
    _, sep = bs.polynomial_belief("separable", 6, bs.simulate("separable", 6, 0, 200), 200, 10)
    assert not info3["capped"] and not sep["capped"]  # a factored belief is never dense


def test_speedup_uses_the_faster_particle_belief_that_reaches_the_target():
    poly = {"update_s": 0.5}
    row = {
        "family": "separable",
        "N": 3,
        "t": 50,
        "polynomial": poly,
        "WeightedParticles": {"update_s": 4.0, "reached": True, "M": 1000, "target": 0.01},
        "ParticleFilter": {"update_s": 2.0, "reached": False, "M": 10**6, "target": 0.01},
    }
    assert bs.speedup([row])[0] == pytest.approx(8.0)
    row["WeightedParticles"]["reached"] = False
    ratio, note = bs.speedup([row])
    assert ratio == pytest.approx(8.0) and "lower bound" in note
    assert np.isnan(bs.speedup([])[0])


def test_main_tiny_run_writes_json_png_and_prints_speedup_last(tmp_path, capsys):
    out = tmp_path / "r.json"
    payload = bs.main(
        [
            "--n",
            "1",
            "3",
            "--t",
            "5",
            "50",
            "--seeds",
            "3",
            "--m-max",
            "1000",
            "--m-per-decade",
            "1",
            "--families",
            "separable",
            "--out",
            str(out),
        ]
    )
    printed = capsys.readouterr().out.strip().splitlines()
    assert printed[-1].startswith("speedup_at_N3=") and float(printed[-1].split("=")[1]) > 0
    saved = json.loads(out.read_text())
    assert saved["speedup_at_N3"] == pytest.approx(payload["speedup_at_N3"])
    assert {(r["N"], r["t"]) for r in saved["rows"]} == {(1, 5), (1, 50), (3, 5), (3, 50)}
    for r in saved["rows"]:
        assert r["polynomial"]["err"] < 1e-12 and r["target"] == 0.01
        for kind in bs.KINDS:
            q = r[kind]
            assert q["M"] in (100, 1000) and (not q["reached"] or q["err"] <= 0.01)
    assert (tmp_path / "r.png").stat().st_size > 10_000
    assert not list(tmp_path.glob("*.tmp"))
