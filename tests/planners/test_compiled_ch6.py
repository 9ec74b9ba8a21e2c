"""Seed Ch.6 on the compiled back end: the cont-MOMDP's drifting θ and the BA-MOMDP's root samples.

* the kernel's normal draws and θ drift match ``ContMOMDP.drift`` in distribution (moments, the
  clipped mass at the simplex's edge, K = 2 and K = 3);
* POMCP on the cont-MOMDP with a particle filter: the two engines agree within sampling error
  (the Welch z / chi-square check of test_compiled_equivalence.py), and a cont-MOMDP whose human
  tires twice as fast fails the check;
* ``BAMOMDPBelief.sample_arrays`` gives the draws of ``sample`` and the posterior's moments;
* the same seed gives the same compiled search.
"""

from __future__ import annotations

import random

import numpy as np
import pytest
from numba import njit

from hybridsa.domains.uav_continuous import make_uav_ba_momdp, make_uav_continuous, make_uav_continuous_problem
from hybridsa.models.cont_momdp import ContMOMDP
from hybridsa.planners.search.compiled import CompiledMCTS
from hybridsa.planners.search.compiled.hidden import drift_theta
from hybridsa.planners.search.compiled.rng import new_state, normal
from hybridsa.planners.search.mcts import MCTSSettings
from tests.planners.test_compiled_equivalence import assert_equivalent

N_DRAWS = 20_000
Z_MAX = 4.0


@njit(cache=True)
def _normals(n, rng):
    out = np.empty(n)
    for i in range(n):
        out[i] = normal(rng)
    return out


@njit(cache=True)
def _drifts(theta0, mu, noise, n, rng):
    """``n`` independent one-step drifts of ``theta0`` (K,) by the kernel's drift_theta: (n, K)."""
    K = theta0.shape[0]
    out = np.empty((n, K))
    th, z = np.empty(K), np.empty(K)
    for i in range(n):
        th[:] = theta0
        drift_theta(th, mu, noise, z, rng)
        out[i] = th
    return out


def python_drifts(model: ContMOMDP, theta0, s, a, n, seed=0) -> np.ndarray:
    rng = random.Random(seed)
    return np.array([model.drift(list(theta0), s, a, rng) for _ in range(n)])


def kernel_drifts(model: ContMOMDP, theta0, s, a, n, seed=1) -> np.ndarray:
    L = model.lower()
    return _drifts(np.asarray(theta0, float), L.drift_mu[s, a].copy(), L.drift_noise, n, new_state(seed))


def assert_same_distribution(py: np.ndarray, co: np.ndarray):
    """Per component: means and variances by z-statistics, and the mass clipped to 0 and to 1."""
    n1, n2 = len(py), len(co)
    for k in range(py.shape[1]):
        a, b = py[:, k], co[:, k]
        z_mean = (a.mean() - b.mean()) / np.sqrt(a.var() / n1 + b.var() / n2)
        # Var of a sample variance ~ (m4 - σ⁴) / n.
        va, vb = a.var(), b.var()
        se_var = np.sqrt((((a - a.mean()) ** 4).mean() - va**2) / n1 + (((b - b.mean()) ** 4).mean() - vb**2) / n2)
        z_var = (va - vb) / se_var
        assert abs(z_mean) < Z_MAX and abs(z_var) < Z_MAX, (k, z_mean, z_var, a.mean(), b.mean(), va, vb)
        for edge in (0.0, 1.0):
            p1, p2 = np.mean(a == edge), np.mean(b == edge)
            p = (p1 * n1 + p2 * n2) / (n1 + n2)
            if 0 < p < 1:
                z = (p1 - p2) / np.sqrt(p * (1 - p) * (1 / n1 + 1 / n2))
                assert abs(z) < Z_MAX, (k, edge, p1, p2)


def test_kernel_normals_are_standard():
    z = _normals(N_DRAWS, new_state(7))
    from scipy.stats import kstest

    assert abs(z.mean()) < 4 / np.sqrt(N_DRAWS) and abs(z.var() - 1) < 4 * np.sqrt(2 / N_DRAWS)
    assert kstest(z, "norm").pvalue > 1e-3


@pytest.mark.parametrize("theta0", [[0.6, 0.4], [0.02, 0.98]])  # inside, and at the edge (clipping)
def test_kernel_drift_matches_model_k2(theta0):
    m = make_uav_continuous(4.0, sigma=0.1)
    assert_same_distribution(
        python_drifts(m, theta0, m.initial_state, 0, N_DRAWS), kernel_drifts(m, theta0, m.initial_state, 0, N_DRAWS)
    )


def three_behaviour_model(sigma=0.15, mean=(-0.1, 0.03, 0.07), scale=1.0) -> ContMOMDP:
    """K = 3 behaviours on a 3-state chain; state 2 is terminal."""
    H = np.zeros((3, 1, 3, 3))
    for i, p in enumerate((0.8, 0.5, 0.2)):
        H[i, 0] = [[1 - p, p, 0.0], [0.0, 1 - p, p], [0.0, 0.0, 1.0]]
    auto = np.array([[[0.4, 0.6, 0.0], [0.0, 0.4, 0.6], [0.0, 0.0, 1.0]]])
    R = np.full((3, 3), -1.0)
    return ContMOMDP(
        H,
        np.asarray(mean) * scale,
        sigma,
        R,
        0,
        [0.5, 0.3, 0.2],
        auto=auto,
        terminal=[False, False, True],
        discount=0.95,
    )


@pytest.mark.parametrize("theta0", [[0.5, 0.3, 0.2], [0.05, 0.05, 0.9]])
def test_kernel_drift_matches_model_k3(theta0):
    m = three_behaviour_model()
    assert_same_distribution(python_drifts(m, theta0, 0, 0, N_DRAWS), kernel_drifts(m, theta0, 0, 0, N_DRAWS))


def test_drift_check_detects_a_different_noise():
    m, other = three_behaviour_model(), three_behaviour_model(sigma=0.18)
    with pytest.raises(AssertionError):
        assert_same_distribution(
            python_drifts(m, [0.5, 0.3, 0.2], 0, 0, N_DRAWS), kernel_drifts(other, [0.5, 0.3, 0.2], 0, 0, N_DRAWS)
        )


def spread_belief(model: ContMOMDP, seed=0, m=60):
    """A particle filter with particles spread over the simplex (the search samples varied θ)."""
    thetas = np.random.default_rng(seed).dirichlet(np.ones(model.K), size=m)
    return model.particle_belief(m, seed=seed, theta0=thetas)


UAV_SETTINGS = {"max_depth": 12, "exploration": 300.0}


def test_cont_momdp_uav_engines_agree():
    # The seed's start: every particle at θ0 = (1, 0), so the searches' θ comes from the drift.
    m = make_uav_continuous(3.0)
    assert_equivalent(m, m.initial_state, m.particle_belief(60, seed=0), 120, UAV_SETTINGS)


def test_cont_momdp_k3_engines_agree():
    m = three_behaviour_model()
    assert_equivalent(m, 0, spread_belief(m), 100, {"max_depth": 8, "exploration": 5.0})


def test_cont_momdp_check_detects_a_faster_drift():
    m, other = make_uav_continuous(3.0), make_uav_continuous(1.5)  # tires in 1.5 tasks, not 3
    with pytest.raises(AssertionError, match="engines disagree"):
        assert_equivalent(m, m.initial_state, m.particle_belief(60, seed=0), 120, UAV_SETTINGS, compiled_model=other)


def updated_ba_belief():
    """The UAV BA-MOMDP's belief after a few human photos (several (θ̃, φ) hypotheses)."""
    p = make_uav_continuous_problem()
    m = make_uav_ba_momdp(p)
    b, s, rng = m.belief(), p.initial_state, random.Random(3)
    x = b.sample(np.random.default_rng(3))
    for _ in range(4):
        s2, x, _, done, o = m.step(s, x, 0, rng)
        b = b.update(s, 0, s2, o)
        s = s2
        if done:
            break
    assert b.num_hypotheses > 1
    return m, b


def test_ba_sample_arrays_are_the_draws_of_sample():
    _m, b = updated_ba_belief()
    objs = b.sample(np.random.default_rng(11), 500)
    idx, phi = b.sample_arrays(np.random.default_rng(11), 500)
    assert idx.shape == (500,) and phi.shape == (500, *b.prior.shape)
    assert idx.tolist() == [o.theta_index for o in objs]
    assert np.array_equal(phi, np.array([o.phi for o in objs]))


def test_ba_sample_arrays_match_the_posterior():
    _m, b = updated_ba_belief()
    n = 20_000
    idx, phi = b.sample_arrays(np.random.default_rng(5), n)
    freq = np.bincount(idx, minlength=len(b.thetas)) / n
    marg = b.marginal()
    se = np.sqrt(marg * (1 - marg) / n) + 1e-12
    assert np.all(np.abs(freq - marg) < Z_MAX * se + 1e-12)
    mean, var = b.expected_phi(), b.var(include_phi=True)[len(b.thetas) :].reshape(b.prior.shape)
    got_mean, got_var = phi.mean(axis=0), phi.var(axis=0)
    live = var > 0
    assert np.all(np.abs(got_mean - mean)[live] < Z_MAX * np.sqrt(var[live] / n))
    assert np.allclose(got_var[live], var[live], rtol=0.06)


def test_compiled_ch6_searches_are_deterministic():
    m = make_uav_continuous(3.0)
    ba, b = updated_ba_belief()
    for model, s0, belief in ((m, m.initial_state, spread_belief(m)), (ba, ba.initial_state, b)):
        runs = [CompiledMCTS(model, MCTSSettings(seed=4, **UAV_SETTINGS)).plan(s0, belief, 400) for _ in range(2)]
        assert runs[0].info["engine"] == "compiled"
        assert np.array_equal(runs[0].visits, runs[1].visits)
        assert np.array_equal(runs[0].q_values, runs[1].q_values, equal_nan=True)
