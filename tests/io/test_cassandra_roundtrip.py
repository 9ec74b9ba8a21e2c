"""The writer and the reader agree: write -> read gives the same arrays; Tiger's file is make_tiger."""

from pathlib import Path

import numpy as np
import pytest
import scipy.sparse as sp

from hybridsa.domains.tiger import make_tiger
from hybridsa.io import bundled, format_pomdp, parse_pomdp, read_pomdp, write_pomdp
from hybridsa.models.sparse_pomdp import SparsePOMDP

DATA = Path(__file__).parent / "data"


def assert_same(pf_a, pf_b):
    for k in ("T", "O"):
        np.testing.assert_allclose(getattr(pf_a.arrays, k).toarray(), getattr(pf_b.arrays, k).toarray(), rtol=0, atol=0)
    np.testing.assert_allclose(pf_a.arrays.R, pf_b.arrays.R, rtol=0, atol=1e-12)
    np.testing.assert_allclose(pf_a.start, pf_b.start, rtol=0, atol=0)
    assert pf_a.arrays.discount == pf_b.arrays.discount


@pytest.mark.parametrize("name", ["entry_forms.pomdp", "matrix_forms.pomdp"])
def test_hand_written_files_round_trip(name, tmp_path):
    a = read_pomdp(DATA / name)
    b = read_pomdp(write_pomdp(tmp_path / name, a.model, a.start))
    assert_same(a, b)
    assert b.names["actions"] == a.names["actions"]


def random_sparse_pomdp(rng, X=40, A=3, Z=4, k=3):
    """A seeded POMDP with k successors per (x, a) row and unequal float probabilities."""
    rows, cols, vals = [], [], []
    for r in range(X * A):
        succ = rng.choice(X, size=k, replace=False)
        p = rng.dirichlet(np.ones(k))
        rows += [r] * k
        cols += succ.tolist()
        vals += p.tolist()
    T = sp.csr_matrix((vals, (rows, cols)), shape=(X * A, X))
    O = rng.dirichlet(np.ones(Z), size=A * X)
    O[O < 0.1] = 0.0
    O /= O.sum(axis=1, keepdims=True)
    R = np.round(rng.normal(size=(X, A)), 3)
    return SparsePOMDP(T, R, sp.csr_matrix(O), discount=0.97)


def test_random_sparse_model_round_trips_exactly(tmp_path):
    rng = np.random.default_rng(7)
    m = random_sparse_pomdp(rng)
    start = rng.dirichlet(np.ones(m.num_hidden))
    pf = read_pomdp(write_pomdp(tmp_path / "r.pomdp", m, start), form="sparse")
    np.testing.assert_allclose(pf.model.T.toarray(), m.T.toarray(), rtol=0, atol=0)
    np.testing.assert_allclose(pf.model.O.toarray(), m.O.toarray(), rtol=0, atol=0)
    np.testing.assert_allclose(pf.model.R, m.R, rtol=0, atol=1e-12)
    np.testing.assert_allclose(pf.start, start, rtol=0, atol=0)
    # written twice, the text is identical (deterministic order)
    assert format_pomdp(pf.model, pf.start) == format_pomdp(m, pf.start)


def test_tiger_file_is_make_tiger():
    pf = read_pomdp(bundled("tiger.pomdp"))
    m = make_tiger("reset")
    assert pf.names["actions"] == ["listen", "open-left", "open-right"]
    np.testing.assert_array_equal(pf.model.T, m.T)
    np.testing.assert_array_equal(pf.model.R, m.R)
    # make_tiger adds a third observation (door-opened) that the continuing Tiger never emits
    # (make_tiger writes 1 - 0.85 = 0.15000000000000002; the file says 0.15)
    np.testing.assert_allclose(pf.model.O, m.O[..., :2], rtol=0, atol=1e-15)
    assert np.all(m.O[..., 2] == 0)
    np.testing.assert_array_equal(pf.start, [0.5, 0.5])
    assert pf.model.discount == m.discount


def test_tiger_writes_back_from_make_tiger():
    m = make_tiger("reset")
    pf = parse_pomdp(format_pomdp(m))
    np.testing.assert_allclose(pf.model.O, m.O, atol=1e-15)
    assert pf.names["observations"] == ["hear-left", "hear-right", "door-opened"]


def test_writer_refuses_a_momdp():
    with pytest.raises(ValueError, match="2 observable states"):
        format_pomdp(make_tiger("episodic"))


def test_reader_models_and_domains_import_no_torch():
    import subprocess
    import sys

    code = (
        "import sys, hybridsa.io, hybridsa.models.sparse_pomdp, hybridsa.domains.rocksample, "
        "hybridsa.domains.tag; print('torch' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "False"
