"""model.lower(): the arrays the compiled search runs on equal the Python models' dynamics."""

from __future__ import annotations

import numpy as np
import pytest

from hybridsa.domains.tiger import make_tiger
from hybridsa.models.lowered import build_lowered
from hybridsa.models.mdp import TabularMDP
from hybridsa.models.outcome_poly import poly_at
from hybridsa.types import ModelError


def row_probs(L, r, theta=None):
    """{(s2, x2, o): probability} of lowered row r (θ rows evaluated with the kernel's own poly_at)."""
    out = {}
    lo, hi = L.row_start[r], L.row_start[r + 1]
    prev = 0.0
    for k in range(lo, hi):
        if L.row_const[r]:
            p, prev = L.out_cum[k] - prev, L.out_cum[k]
        else:
            p = poly_at.py_func(L.out_term_start, L.term_coef, L.term_fac_start, L.fac_var, L.fac_pow, k, theta)
        key = (int(L.out_s2[k]), int(L.out_x2[k]), int(L.out_o[k]))
        out[key] = out.get(key, 0.0) + p
    return out


@pytest.mark.parametrize("variant", ["reset", "episodic"])
def test_tiger_rows_are_T_times_O(variant):
    m = make_tiger(variant)
    L = m.lower()
    S, X, A, Z = m.num_states, m.num_hidden, m.num_actions, m.num_observations
    assert (L.family, L.hidden, L.num_observations, L.theta_dim) == ("tabular", "categorical", Z, 0)
    for s in range(S):
        for x in range(X):
            for a in range(A):
                got = row_probs(L, (s * X + x) * A + a)
                dense = np.zeros((S, X, Z))
                for (s2, x2, o), p in got.items():
                    dense[s2, x2, o] = p
                np.testing.assert_allclose(dense, m.T[s, x, a][:, :, None] * m.O[a], atol=1e-12)
                k = L.row_start[(s * X + x) * A + a]
                assert L.out_reward[k] == m.R[s, x, a]


def test_mdp_rows_and_ignored_hidden_part():
    rng = np.random.default_rng(0)
    T = rng.dirichlet(np.ones(4), size=(4, 2))
    m = TabularMDP(T, rng.normal(size=(4, 2)), discount=0.9, terminal=[3])
    L = m.lower()
    assert L.hidden == "ignored" and L.num_hidden == 1
    for s in range(4):
        for a in range(2):
            got = row_probs(L, s * 2 + a)
            np.testing.assert_allclose([got.get((s2, 0, s2), 0.0) for s2 in range(4)], T[s, a], atol=1e-12)
    x, theta = L.encode_samples([5, 7, 9])  # whatever x the belief gives, an MDP ignores it
    assert x.tolist() == [0, 0, 0] and theta.shape == (3, 0)


@pytest.mark.parametrize("domain", ["grid5", "skill_chain"])
def test_hppmdp_polynomials_match_outcome_probs(domain):
    if domain == "grid5":
        from hybridsa.domains.grid5 import make_grid5

        m = make_grid5()
    else:
        from hybridsa.domains.skill_chain import make_skill_chain

        m = make_skill_chain(2)
    L = m.lower()
    assert (L.family, L.hidden, L.theta_dim, L.num_hidden) == ("hppmdp", "theta", m.dim, 1)
    rng = np.random.default_rng(1)
    for theta in rng.random((5, m.dim)):
        for s, a in m.rows:
            got = row_probs(L, s * m.num_actions + a, theta)
            want = m.outcome_probs(s, a, theta)
            assert {k[0] for k in got} == set(want)
            for (s2, _, o), p in got.items():
                assert o == s2 and p == pytest.approx(want[s2], abs=1e-12)
    # A terminal state has no rows: the kernel sees an empty outcome range.
    for s in np.flatnonzero(m.terminal):
        for a in range(m.num_actions):
            assert L.row_start[s * m.num_actions + a] == L.row_start[s * m.num_actions + a + 1]


def joint_probs(L, r, a, x, theta):
    """{(s2, x2, o): probability} of row r followed by the kernel's level draw (level_group)."""
    got = row_probs(L, r, theta)
    g = L.level_group[a]
    if g < 0:
        return got
    X = L.num_hidden
    return {(s2, l2, o): p * theta[(g * X + x) * X + l2] for (s2, _, o), p in got.items() for l2 in range(X)}


def test_ba_momdp_rows_are_level_T_times_phi():
    from hybridsa.domains.uav_continuous import make_uav_ba_momdp, make_uav_continuous_problem

    m = make_uav_ba_momdp(make_uav_continuous_problem())
    L = m.lower()
    b = m.belief()
    smp = b.sample(np.random.default_rng(0), 3)
    x, theta = L.encode_samples(smp)
    assert x.tolist() == [s.theta_index for s in smp] and theta.shape == (3, L.theta_dim)
    # The array path draws the same samples from the same stream.
    xa, tha = L.sample_root(b, np.random.default_rng(0), 3)
    assert np.array_equal(xa, x) and np.array_equal(tha, theta)
    assert L.level_group.tolist() == [a if a < m.num_human else -1 for a in range(m.num_actions)]
    phi = smp[0].phi  # (G, levels, levels)
    S, X, A = L.num_states, L.num_hidden, L.num_actions
    for s in range(S):
        for lv in range(X):
            for a in range(A):
                r = (s * X + lv) * A + a
                assert L.row_const[r]
                got = {(s, lv, s): 1.0} if m.is_terminal(s) else joint_probs(L, r, a, lv, theta[0])
                want = {}
                if m.is_terminal(s):
                    want[(s, lv, s)] = 1.0
                elif a < m.num_human:
                    for s2 in np.flatnonzero(m.level_T[a, lv, s] > 0):
                        for l2 in range(X):
                            want[(int(s2), l2, int(s2))] = m.level_T[a, lv, s, s2] * phi[a, lv, l2]
                else:
                    for s2 in np.flatnonzero(m.cont.auto[a - m.num_human, s] > 0):
                        want[(int(s2), lv, int(s2))] = m.cont.auto[a - m.num_human, s, s2]
                assert got.keys() == want.keys()
                for key, p in want.items():
                    assert got[key] == pytest.approx(p, abs=1e-12)


def test_cont_momdp_rows_are_the_theta_mixture():
    from hybridsa.domains.uav_continuous import make_uav_continuous

    m = make_uav_continuous(4.0)
    L = m.lower()
    assert (L.family, L.hidden, L.num_hidden, L.theta_dim) == ("contmomdp", "theta", 1, m.K)
    assert L.drift_act.tolist() == [True, False] and L.drift_noise == m.sigma
    assert np.allclose(L.drift_mu[:, 0], m.drift_mean[:, 0]) and not L.drift_mu[:, 1].any()
    theta = np.array([0.35, 0.65])
    A = m.num_actions
    for s in range(m.num_states):
        for a in range(A):
            got = row_probs(L, s * A + a, theta)
            if m.is_terminal(s):
                assert got == {}
                continue
            want = {
                (int(j), 0, int(j)): m.transition_prob(s, theta, a, j)
                for j in range(m.num_states)
                if m.transition_prob(s, theta, a, j) > 0
            }
            assert got.keys() == want.keys()
            for key, p in want.items():
                assert got[key] == pytest.approx(p, abs=1e-12)


def test_bad_lowering_input_is_refused():
    with pytest.raises(ModelError, match="sums to"):
        build_lowered("tabular", "categorical", 1, 1, 1, 1, 0, 1.0, [(0,)], [False], [[(0, 0, 0, 0.0, False, 0.7)]])
    with pytest.raises(ModelError, match="expected 2 rows"):
        build_lowered("tabular", "categorical", 1, 1, 2, 1, 0, 1.0, [(0,)], [False], [None])
    with pytest.raises(ModelError, match="out of range"):
        build_lowered("tabular", "categorical", 1, 1, 1, 1, 0, 1.0, [(0,)], [False], [[(3, 0, 0, 0.0, False, 1.0)]])
    L = make_tiger().lower()
    with pytest.raises(ValueError, match="ints in"):
        L.encode_samples([0, 2])
