"""SparsePOMDP behaves as the dense TabularPOMDP; its beliefs update as CategoricalBelief does."""

import math
import random

import numpy as np
import pytest
import scipy.sparse as sp

from hybridsa.beliefs.categorical import CategoricalBelief
from hybridsa.beliefs.sparse_categorical import SparseCategoricalBelief
from hybridsa.domains.tiger import HEAR_LEFT, LISTEN, OPEN_LEFT, make_tiger
from hybridsa.models.sparse_pomdp import SparsePOMDP
from hybridsa.planners.search.mcts import MCTS
from hybridsa.types import ImpossibleObservation, ModelError
from tests.contracts import assert_raises_impossible, check_belief, check_planner
from tests.io.test_cassandra_roundtrip import random_sparse_pomdp


def test_outcome_rows_match_the_dense_model():
    dense = make_tiger("reset")
    sparse = SparsePOMDP.from_dense(dense)
    for x in range(2):
        for a in range(3):
            d_outs, d_cum = dense._rows[x * 3 + a]
            s_outs, s_cum = sparse._build_row(x * 3 + a)
            assert s_outs == d_outs
            np.testing.assert_allclose(s_cum, d_cum, atol=1e-15)


def test_step_frequencies():
    m = SparsePOMDP.from_dense(make_tiger("reset"))
    rng = random.Random(0)
    obs = [m.step(0, 0, LISTEN, rng)[4] for _ in range(20000)]
    assert abs(np.mean(np.array(obs) == HEAR_LEFT) - 0.85) < 0.01
    s2, _, r, done, o = m.step(0, 1, OPEN_LEFT, rng)
    assert (s2, r, done) == (0, 10.0, False) and o in (0, 1)


def test_step_batch_frequencies():
    rng = np.random.default_rng(1)
    m = random_sparse_pomdp(rng, X=6, A=2, Z=3)
    x = np.full(60000, 4)
    a = np.ones(60000, dtype=np.int64)
    s2, x2, r, done = m.step_batch(np.zeros_like(x), x, a, rng)
    freq = np.bincount(x2, minlength=6) / len(x2)
    np.testing.assert_allclose(freq, m.T.toarray()[4 * 2 + 1], atol=0.01)
    assert np.all(r == m.R[4, 1]) and not done.any() and np.all(s2 == 0)


def test_beliefs_agree_with_the_dense_update():
    rng = np.random.default_rng(3)
    m = random_sparse_pomdp(rng, X=30, A=3, Z=4)
    dense_b = CategoricalBelief.uniform(30, m)  # CategoricalBelief with sparse likelihoods
    sparse_b = SparseCategoricalBelief.uniform(30, m)
    ref = np.full(30, 1 / 30)
    T, O = m.T.toarray().reshape(30, 3, 30), m.O.toarray().reshape(3, 30, 4)
    fast = random.Random(0)
    x = 0
    for _ in range(6):
        a = int(rng.integers(3))
        _, x, _, _, o = m.step(0, x, a, fast)
        joint = (ref @ T[:, a, :]) * O[a, :, o]  # the textbook update, dense
        ref = joint / joint.sum()
        dense_b, sparse_b = dense_b.update(0, a, 0, o), sparse_b.update(0, a, 0, o)
        np.testing.assert_allclose(dense_b.probs, ref, atol=1e-12)
        np.testing.assert_allclose(sparse_b.probs, ref, atol=1e-12)
        assert sparse_b.log_evidence == pytest.approx(dense_b.log_evidence, abs=1e-12)


def test_sparse_belief_contract_and_impossible_observation():
    m = SparsePOMDP.from_dense(make_tiger("reset"))
    b = SparseCategoricalBelief.uniform(2, m)
    check_belief(b, (0, LISTEN, 0, HEAR_LEFT))
    post = b.update(0, LISTEN, 0, HEAR_LEFT)
    np.testing.assert_allclose(post.probs, [0.85, 0.15])
    assert post.log_evidence == pytest.approx(math.log(0.5))
    # observation 2 (door-opened) never follows listening
    err = assert_raises_impossible(b, (0, LISTEN, 0, 2))
    assert isinstance(err, ImpossibleObservation)


def test_planner_contract_on_the_sparse_model():
    m = SparsePOMDP.from_dense(make_tiger("reset"))
    check_planner(MCTS(m, max_depth=5, exploration=20), 0, SparseCategoricalBelief.uniform(2, m), m)
    # same seed, same draws: the sparse model is the dense one, step for step
    dense = make_tiger("reset")
    q_d = MCTS(dense, max_depth=5, exploration=20).plan(0, CategoricalBelief.uniform(2, dense), 500).q_values
    q_s = MCTS(m, max_depth=5, exploration=20).plan(0, SparseCategoricalBelief.uniform(2, m), 500).q_values
    np.testing.assert_allclose(q_s, q_d, rtol=0, atol=1e-9)


def test_bad_rows_name_state_and_action():
    T = sp.csr_matrix(np.array([[1.0, 0.0], [0.5, 0.4], [0.0, 1.0], [0.0, 1.0]]))
    O = sp.csr_matrix(np.ones((4, 1)))
    names = {"hidden": ["h0", "h1"], "actions": ["go", "wait"]}
    with pytest.raises(ModelError, match=r"T row \(state h0, action wait\) sums to 0.9"):
        SparsePOMDP(T, np.zeros((2, 2)), O, names=names)
    T2 = sp.csr_matrix(np.array([[1.0, 0.0], [1.5, -0.5], [0.0, 1.0], [0.0, 1.0]]))
    with pytest.raises(ModelError, match=r"T row \(state h0, action wait\): entry 1.5"):
        SparsePOMDP(T2, np.zeros((2, 2)), O, names=names)
    O2 = sp.csr_matrix(np.array([[1.0], [1.0], [0.7], [1.0]]))
    with pytest.raises(ModelError, match=r"O row \(action wait, end state h0\) sums to 0.7"):
        SparsePOMDP(sp.csr_matrix(np.eye(2).repeat(2, axis=0)), np.zeros((2, 2)), O2, names=names)


def test_memory_is_sparse():
    rng = np.random.default_rng(0)
    m = random_sparse_pomdp(rng, X=2000, A=4, Z=3)
    dense_T_bytes = 2000 * 4 * 2000 * 8
    assert m.nbytes() < dense_T_bytes / 100
