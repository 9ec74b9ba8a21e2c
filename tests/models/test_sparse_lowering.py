"""SparsePOMDP.lower(): the compiled search's arrays equal the sparse file model's dynamics, and the compiled search on
them agrees with the Python engine (with a perturbed lowering as the control that must fail both checks)."""

from __future__ import annotations

import dataclasses
import random
import time

import numpy as np
import pytest
import scipy.sparse as sp
from scipy.stats import chisquare

import hybridsa
from hybridsa.beliefs.categorical import CategoricalBelief
from hybridsa.io import bundled, format_pomdp, parse_pomdp, read_pomdp, write_pomdp
from hybridsa.models.sparse_pomdp import SparsePOMDP
from tests.io.test_cassandra_roundtrip import random_sparse_pomdp
from tests.planners.test_compiled_equivalence import assert_equivalent


def lowered_rows(L, r):
    """Lowered row r as ``[(s', x', o, reward, done, probability)]`` in its order (probabilities from term_coef)."""
    return [
        (int(L.out_s2[k]), int(L.out_x2[k]), int(L.out_o[k]), float(L.out_reward[k]), bool(L.out_done[k]))
        + (float(L.term_coef[k]),)
        for k in range(L.row_start[r], L.row_start[r + 1])
    ]


def with_lowering(model: SparsePOMDP, lowered) -> SparsePOMDP:
    """A fresh copy of ``model`` whose ``lower()`` returns ``lowered`` (the compiled planner memoises per object)."""
    twin = SparsePOMDP(model.T, model.R, model.O, model.discount, model.terminal_hidden, model.names)
    twin.lower = lambda: lowered
    return twin


def swapped(L, rows):
    """``L`` with the first and last outcome probabilities of each row in ``rows`` swapped (cumulatives redone)."""
    prob, cum = L.term_coef.copy(), L.out_cum.copy()
    for r in rows:
        lo, hi = L.row_start[r], L.row_start[r + 1]
        prob[[lo, hi - 1]] = prob[[hi - 1, lo]]
        cum[lo:hi] = np.cumsum(prob[lo:hi])
        cum[hi - 1] = 1.0
    return dataclasses.replace(L, term_coef=prob, out_cum=cum)


def tagavoid_sized(seed=0, X=870, A=5, Z=30, k=3):
    """A seeded SparsePOMDP of TagAvoid's size with k successors and k observations per row."""
    rng = np.random.default_rng(seed)

    def table(rows, cols):
        idx = np.argpartition(rng.random((rows, cols)), k, axis=1)[:, :k]
        p = rng.dirichlet(np.ones(k), size=rows)
        return sp.csr_matrix((p.ravel(), idx.ravel(), np.arange(0, rows * k + 1, k)), shape=(rows, cols))

    return SparsePOMDP(table(X * A, X), rng.normal(size=(X, A)), table(A * X, Z), discount=0.95)


# ----- the arrays -----


def test_tiger_file_rows_are_exactly_T_times_O():
    """Tiger read sparsely from the bundled file (and from the writer's text): every probability is T * O exactly."""
    for pf in (
        read_pomdp(bundled("tiger.pomdp"), form="sparse"),
        parse_pomdp(format_pomdp(read_pomdp(bundled("tiger.pomdp")).model), form="sparse"),
    ):
        m = pf.model
        assert isinstance(m, SparsePOMDP)
        L = m.lower()
        X, A, Z = 2, 3, 2
        assert (L.family, L.hidden, L.num_states, L.num_hidden, L.num_actions, L.num_observations) == (
            "tabular",
            "categorical",
            1,
            X,
            A,
            Z,
        )
        T, O = m.T.toarray().reshape(X, A, X), m.O.toarray().reshape(A, X, Z)
        for x in range(X):
            for a in range(A):
                expect = [
                    (0, x2, o, float(m.R[x, a]), False, T[x, a, x2] * O[a, x2, o])
                    for x2 in range(X)
                    for o in range(Z)
                    if T[x, a, x2] * O[a, x2, o] > 0
                ]
                assert lowered_rows(L, x * A + a) == expect  # exact: order, rewards and probabilities
        listen = lowered_rows(L, 0 * A + 0)  # tiger left, listen: hear left 0.85, right 0.15
        assert [p for *_, p in listen] == [0.85, 0.15] and listen[0][3] == -1.0
        assert L.legal.tolist() == [[0, 1, 2]] and L.legal_count.tolist() == [3] and not L.terminal.any()


def test_the_dense_file_model_lowers_to_the_same_rows():
    """form="auto" reads Tiger densely (TabularPOMDP): its lowering has the sparse one's rows and outcomes."""
    dense = read_pomdp(bundled("tiger.pomdp")).model
    sparse = read_pomdp(bundled("tiger.pomdp"), form="sparse").model
    assert not isinstance(dense, SparsePOMDP)
    Ld, Ls = dense.lower(), sparse.lower()
    for f in ("row_start", "out_s2", "out_x2", "out_o", "out_reward", "out_done", "legal", "legal_count", "terminal"):
        assert np.array_equal(getattr(Ld, f), getattr(Ls, f)), f
    np.testing.assert_allclose(Ld.term_coef, Ls.term_coef, rtol=0, atol=1e-15)
    np.testing.assert_allclose(Ld.out_cum, Ls.out_cum, rtol=0, atol=1e-15)


def test_lowered_rows_are_the_rows_step_samples_from():
    """Every row: step's outcomes in step's order, and bit-for-bit step's cumulative probabilities (so a uniform
    draw picks the same outcome in either engine); terminal hidden states end the episode in both."""
    rng = np.random.default_rng(4)
    base = random_sparse_pomdp(rng, X=25, A=3, Z=4)
    term = np.zeros(25, dtype=bool)
    term[[3, 17]] = True
    m = SparsePOMDP(base.T, base.R, base.O, base.discount, terminal_hidden=term)
    L = m.lower()
    assert L.num_states == 1 and len(L.row_start) == 25 * 3 + 1
    for r in range(25 * 3):
        outs, cum = m._build_row(r)
        lo, hi = L.row_start[r], L.row_start[r + 1]
        got = [
            (int(L.out_s2[k]), int(L.out_x2[k]), float(L.out_reward[k]), bool(L.out_done[k]), int(L.out_o[k]))
            for k in range(lo, hi)
        ]
        assert got == outs, r
        assert L.out_cum[lo:hi].tolist() == cum, r
    assert L.out_done.any() and np.array_equal(L.out_done, term[L.out_x2])


def row_pvalue(m, L, r, n=20_000, seed=0):
    """Chi-square p of ``n`` ``step`` draws of row r against the lowered probabilities of row r."""
    x, a = divmod(r, m.num_actions)
    rng = random.Random(seed)
    lo, hi = L.row_start[r], L.row_start[r + 1]
    index = {(int(L.out_x2[k]), int(L.out_o[k])): k - lo for k in range(lo, hi)}
    counts = np.zeros(hi - lo)
    for _ in range(n):
        _, x2, _, _, o = m.step(0, x, a, rng)
        counts[index[(x2, o)]] += 1
    return chisquare(counts, n * L.term_coef[lo:hi]).pvalue


def test_lowered_probabilities_match_step_frequencies_and_the_likelihood():
    """The lowering is checked against the model's own two views: step's frequencies (chi-square) and
    likelihood(0, a, 0, o)[x, x'] (exact); a lowering with two outcome probabilities swapped fails both."""
    rng = np.random.default_rng(5)
    m = random_sparse_pomdp(rng, X=12, A=2, Z=3)
    L = m.lower()
    rows = [r for r in range(0, 24, 5) if len(set(np.round(L.term_coef[L.row_start[r] : L.row_start[r + 1]], 3))) > 1]
    assert len(rows) >= 3
    for r in rows:
        assert row_pvalue(m, L, r) > 1e-4, r
    bad = swapped(L, rows)
    for r in rows:
        assert row_pvalue(m, bad, r) < 1e-6, r  # the control: the check sees a swap
    for L_, ok in ((L, True), (bad, False)):
        match = True
        for r in rows:
            x, a = divmod(r, 2)
            for s2, x2, o, _rew, _done, p in lowered_rows(L_, r):
                match &= abs(m.likelihood(0, a, 0, o)[x, x2] - p) < 1e-15
        assert match == ok


def test_a_tagavoid_sized_file_lowers_in_well_under_a_second():
    m = tagavoid_sized()
    t = time.perf_counter()
    L = m.lower()
    seconds = time.perf_counter() - t
    assert seconds < 0.5, f"lowering took {seconds:.2f} s"
    assert len(L.out_s2) == 870 * 5 * 3 * 3
    np.testing.assert_allclose(np.add.reduceat(L.term_coef, L.row_start[:-1]), 1.0, atol=1e-12)


# ----- the search -----


def small_file_model(tmp_path):
    """A random 8-state sparse POMDP, written as a .pomdp file and read back sparsely (with its start belief)."""
    rng = np.random.default_rng(11)
    m = random_sparse_pomdp(rng, X=8, A=3, Z=3, k=2)
    start = rng.dirichlet(np.ones(8))
    return read_pomdp(write_pomdp(tmp_path / "small.pomdp", m, start), form="sparse")


def test_compiled_search_on_a_sparse_file_agrees_with_the_python_engine(tmp_path):
    """Root Q, visit fractions and chosen actions of 100 Python and 300 compiled searches, by the Welch-z /
    chi-square check of tests/planners/test_compiled_equivalence.py, from the file's SparseCategoricalBelief."""
    pf = small_file_model(tmp_path)
    assert isinstance(pf.model, SparsePOMDP)
    assert_equivalent(pf.model, 0, pf.prior(), 300, {"max_depth": 4, "exploration": 3.0})


def test_the_search_check_fails_on_a_perturbed_lowering(tmp_path):
    """The control: the same check, the compiled engine on a lowering with outcome probabilities swapped."""
    pf = small_file_model(tmp_path)
    L = pf.model.lower()
    uneven = [
        r
        for r in range(len(L.row_start) - 1)
        if abs(L.term_coef[L.row_start[r]] - L.term_coef[L.row_start[r + 1] - 1]) > 0.1
    ]
    with pytest.raises(AssertionError, match="engines disagree"):
        assert_equivalent(
            pf.model,
            0,
            pf.prior(),
            300,
            {"max_depth": 4, "exploration": 3.0},
            compiled_model=with_lowering(pf.model, swapped(L, uneven)),
        )


def test_make_planner_runs_compiled_on_a_sparse_file_with_either_categorical_belief(tmp_path):
    pf = small_file_model(tmp_path)
    for belief in (pf.prior(), CategoricalBelief(pf.start, pf.model)):
        res = hybridsa.make_planner(pf, max_depth=6, seed=0).plan(0, belief, 500)
        assert res.info["engine"] == "compiled" and res.simulations == 500
        assert res.action in pf.model.actions(0)
    co = hybridsa.CompiledMCTS(tagavoid_sized(), max_depth=10, seed=0)
    m = co.model
    from hybridsa.beliefs.sparse_categorical import SparseCategoricalBelief

    res = co.plan(0, SparseCategoricalBelief.uniform(m.num_hidden, m), 2000)
    assert res.simulations == 2000 and res.visits.sum() == 2000
