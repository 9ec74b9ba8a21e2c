"""The writer refuses what the reader would refuse, before writing anything (reliability issue, item 5)."""

import numpy as np
import pytest
import scipy.sparse as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from hybridsa.domains.tiger import make_tiger
from hybridsa.io import format_pomdp, parse_pomdp, read_pomdp, write_pomdp
from hybridsa.models.sparse_pomdp import SparsePOMDP
from hybridsa.types import ModelError


def tiger_sparse():
    return SparsePOMDP.from_dense(make_tiger("reset"))


def corrupt(model, **changes):
    """A copy of ``model`` with attributes replaced after validation (as a user's code might)."""
    bad = SparsePOMDP.__new__(SparsePOMDP)
    bad.__dict__.update(model.__dict__)
    bad.__dict__.update(changes)
    return bad


def with_data(M, i, v):
    M = M.copy()
    M.data[i] = v
    return M


@pytest.mark.parametrize(
    "make_bad, fragment",
    [
        (lambda m: corrupt(m, T=with_data(m.T, 0, np.nan)), r"T row \(state 0, action 0\) has entry nan"),
        (lambda m: corrupt(m, T=with_data(m.T, 0, 0.5)), r"T row \(state 0, action 0\) sums to 0.5, not 1"),
        (lambda m: corrupt(m, O=with_data(m.O, 0, -0.15)), r"O row \(action 0, end state 0\) has entry -0.15"),
        (lambda m: corrupt(m, O=with_data(m.O, 0, np.inf)), r"O row \(action 0, end state 0\) has entry inf"),
        (lambda m: corrupt(m, R=np.where(m.R == 10, np.nan, m.R)), r"R\(state 0, action 2\) = nan is not finite"),
        (lambda m: corrupt(m, O=sp.csr_matrix(m.O.toarray()[:, :2])), r"O has shape \(6, 2\), expected \(6, 3\)"),
        (lambda m: corrupt(m, T=sp.csr_matrix(m.T.toarray()[:5])), r"T has shape \(5, 2\), expected \(6, 2\)"),
        (lambda m: corrupt(m, discount=1.5), r"discount 1.5 is not in \[0, 1\]"),
    ],
)
def test_bad_models_are_refused_before_anything_is_written(make_bad, fragment, tmp_path):
    bad = make_bad(tiger_sparse())
    path = tmp_path / "bad.pomdp"
    with pytest.raises(ModelError, match=fragment):
        write_pomdp(path, bad)
    assert not path.exists()
    path.write_text("keep me")
    with pytest.raises(ModelError):
        write_pomdp(path, bad)
    assert path.read_text() == "keep me"  # an existing file is left as it was
    assert [p.name for p in tmp_path.iterdir()] == ["bad.pomdp"]  # no temporary left behind


@pytest.mark.parametrize(
    "start, fragment",
    [
        ([0.5, np.nan], r"start\[1\] = nan is not a probability"),
        ([0.7, 0.7], "start distribution sums to 1.4"),
        ([1.5, -0.5], r"start\[0\] = 1.5"),
    ],
)
def test_bad_start_vectors_are_refused(start, fragment):
    with pytest.raises(ModelError, match=fragment):
        format_pomdp(tiger_sparse(), start)


def test_rows_the_reader_renormalises_are_written():
    """Rows within the reader's tolerance (1e-5) are accepted: published 6-decimal files."""
    m = tiger_sparse()
    T = m.T.copy()
    T.data = np.round(T.data / 3, 6) * 3  # sums off by ~1e-6
    with pytest.warns(UserWarning, match="renormalised 6 T row"):
        pf = parse_pomdp(format_pomdp(corrupt(m, T=T)))
    assert pf.model.num_hidden == 2


@st.composite
def small_pomdps(draw):
    X, A, Z = draw(st.integers(1, 5)), draw(st.integers(1, 3)), draw(st.integers(1, 4))
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    T = rng.dirichlet(np.ones(X), size=X * A) * (rng.random((X * A, X)) < 0.6)
    T[np.arange(X * A), rng.integers(0, X, X * A)] += 0.1  # every row keeps some mass
    O = rng.dirichlet(np.ones(Z), size=A * X) + (rng.random((A * X, Z)) < 0.3)
    R = np.round(rng.normal(size=(X, A)) * 10 ** draw(st.integers(-3, 6)), 4)
    start = rng.dirichlet(np.ones(X))
    m = SparsePOMDP(T / T.sum(1, keepdims=True), R, O / O.sum(1, keepdims=True), discount=draw(st.floats(0, 1)))
    return m, start


@settings(max_examples=40, deadline=None)
@given(small_pomdps())
def test_random_models_round_trip(case):
    m, start = case
    pf = parse_pomdp(format_pomdp(m, start), form="sparse")
    np.testing.assert_array_equal(pf.model.T.toarray(), m.T.toarray())
    np.testing.assert_array_equal(pf.model.O.toarray(), m.O.toarray())
    np.testing.assert_allclose(pf.model.R, m.R, rtol=1e-12, atol=0)
    np.testing.assert_array_equal(pf.start, start)
    assert pf.model.discount == m.discount


def test_write_then_read_a_file(tmp_path):
    m = tiger_sparse()
    pf = read_pomdp(write_pomdp(tmp_path / "t.pomdp", m, [0.25, 0.75]), form="sparse")
    np.testing.assert_array_equal(pf.model.T.toarray(), m.T.toarray())
    np.testing.assert_array_equal(pf.start, [0.25, 0.75])
