"""The Cassandra reader on hand-written files: every form of the format, with hand-computed arrays."""

from pathlib import Path

import numpy as np
import pytest

from hybridsa.io import CassandraFormatError, parse_pomdp, read_pomdp

DATA = Path(__file__).parent / "data"

HEADER = "discount: 0.9\nstates: left mid right\nactions: a b\nobservations: 2\n"
BODY = "T: * identity\nO: * uniform\n"


def dense(pf):
    """(T (X, A, X'), O (A, X', Z), R (X, A)) of a parsed file, whatever its storage."""
    X, A = pf.arrays.R.shape
    return (pf.arrays.T.toarray().reshape(X, A, X), pf.arrays.O.toarray().reshape(A, X, -1), pf.arrays.R)


def test_entry_forms():
    pf = read_pomdp(DATA / "entry_forms.pomdp")
    T, O, R = dense(pf)
    stay, move = 0, 1
    np.testing.assert_array_equal(T[:, stay, :], np.eye(3))
    np.testing.assert_array_equal(T[:, move, :], [[0, 0.6, 0.4], [0, 0, 1], [1, 0, 0]])
    np.testing.assert_array_equal(O[stay], np.full((3, 2), 0.5))
    np.testing.assert_array_equal(O[move], [[0.5, 0.5], [0.5, 0.5], [0.9, 0.1]])
    # R(0, move) = 0.6 * 5 (lands in 1) + 0.4 * 0.9 * (-1) (lands in 2, sees 0) + 0.4 * 0.1 * 3
    np.testing.assert_allclose(R, [[-1, 2.76], [-1, -1], [-1, -1]], atol=1e-12)
    np.testing.assert_array_equal(pf.start, [0.2, 0.3, 0.5])
    assert pf.model.discount == 0.9 and pf.names["actions"] == ["stay", "move"]
    assert pf.names["hidden"] == ["0", "1", "2"]


def test_matrix_forms():
    pf = read_pomdp(DATA / "matrix_forms.pomdp")
    T, O, R = dense(pf)
    a0, a1, a2 = 0, 1, 2
    np.testing.assert_array_equal(T[:, a0, :], np.eye(3))
    np.testing.assert_allclose(T[:, a1, :], [[0.2, 0.3, 0.5], [1 / 3] * 3, [1 / 3] * 3])
    # the matrix, then the 'reset' row (the start distribution) for mid
    np.testing.assert_array_equal(T[:, a2, :], [[0.5, 0.5, 0], [0.5, 0, 0.5], [0.5, 0, 0.5]])
    np.testing.assert_array_equal(O[a0], [[0.9, 0.1], [0.5, 0.5], [0.1, 0.9]])
    np.testing.assert_array_equal(O[a1], np.full((3, 2), 0.5))
    np.testing.assert_array_equal(O[a2], [[0.5, 0.5], [1, 0], [0.5, 0.5]])
    assert pf.values == "cost"
    # costs become negative rewards; a0 from left: lands in left, cost 0.9 * 1 + 0.1 * 2
    # a2: cost 1 in left/right, 7 in mid (observation dark for sure)
    np.testing.assert_allclose(R, [[-1.1, -2, -(0.5 + 3.5)], [0, -2, -1], [0, -2, -1]], atol=1e-12)
    np.testing.assert_array_equal(pf.start, [0.5, 0, 0.5])


@pytest.mark.parametrize(
    "line, expected",
    [
        ("start: uniform", [1 / 3] * 3),
        ("start: mid", [0, 1, 0]),
        ("start: 2", [0, 0, 1]),
        ("start: 0.1 0.2 0.7", [0.1, 0.2, 0.7]),
        ("start include: left mid", [0.5, 0.5, 0]),
        ("start exclude: left", [0, 0.5, 0.5]),
        ("start exclude: 0 2", [0, 1, 0]),
        ("", [1 / 3] * 3),
    ],
)
def test_every_start_form(line, expected):
    pf = parse_pomdp(HEADER + line + "\n" + BODY)
    np.testing.assert_allclose(pf.start, expected)


def test_row_uniform_and_square_observation_identity():
    text = "discount: 1\nstates: 2\nactions: 1\nobservations: 2\nT: 0 : 0\nuniform\nT: 0 : 1\n0 1\nO: 0 identity\n"
    T, O, _ = dense(parse_pomdp(text))
    np.testing.assert_array_equal(T[:, 0, :], [[0.5, 0.5], [0, 1]])
    np.testing.assert_array_equal(O[0], np.eye(2))


def test_later_wildcard_overrides_earlier_specific_reward():
    text = HEADER + BODY + "R: a : mid : * : * 4\nR: * : * : * : * 1\nR: b : left : left : 1 9\n"
    R = parse_pomdp(text).arrays.R
    # the wildcard line comes last for (a, mid), so 1; (b, left) lands in left and sees 1 w.p. 0.5
    np.testing.assert_allclose(R, [[1, 0.5 * 1 + 0.5 * 9], [1, 1], [1, 1]])


def test_tolerance_renormalises_with_warning_and_refuses_beyond():
    near = HEADER + "T: * identity\nT: a : left\n0.5 0.499995 0\nO: * uniform\n"
    with pytest.warns(UserWarning, match=r"renormalised 1 T row.*\(action a, state left\)"):
        pf = parse_pomdp(near)
    np.testing.assert_allclose(pf.arrays.T.toarray()[0], [0.5 / 0.999995, 0.499995 / 0.999995, 0])
    far = near.replace("0.499995", "0.49995")
    with pytest.raises(CassandraFormatError, match=r"line 6: T row \(action a, state left\) sums to") as err:
        parse_pomdp(far)
    assert err.value.line == 6 and err.value.text == "T: a : left"  # the statement that set the row
    with pytest.warns(UserWarning):
        parse_pomdp(far, tolerance=1e-4)


def test_six_decimal_rows_pass_at_the_default_tolerance():
    # Tag-style rows: three thirds at 6 decimals sum to 0.999999
    text = HEADER + "T: * identity\nT: a : left\n0.333333 0.333333 0.333333\nO: * uniform\n"
    with pytest.warns(UserWarning, match="renormalised"):
        pf = parse_pomdp(text)
    np.testing.assert_allclose(pf.arrays.T.toarray()[0], [1 / 3] * 3, atol=1e-15)


@pytest.mark.parametrize(
    "text, line, fragment",
    [
        (HEADER + "T: a : nowhere : left 1\n", 5, "unknown state 'nowhere'"),
        (HEADER + "T: a : left : left 1.5\n", 5, "not a probability"),
        (HEADER + "T: a\n1 0 0\n0 1\n", 5, "expected 9 numbers, found 5 before the end"),
        (HEADER + "T: a\n1 0 0\n0 1\nO: * uniform\n", 8, "expected 9 numbers, found 5 before 'O'"),
        (HEADER + "T: c : 0 : 0 1\n", 5, "unknown action 'c'"),
        (HEADER + "T: a : 3 : 0 1\n", 5, "index '3' is not in 0..2"),
        (HEADER + "Q: a : 0 : 0 1\n", 5, "expected a statement"),
        (HEADER + "T: a : 0 : 0 0.5%\n", 5, "got '0.5%'"),
        (HEADER + "values: utility\n", 5, "values must be 'reward' or 'cost'"),
        ("discount: 0.9\nT: a : 0 : 0 1\n", 2, "before the preamble declares states"),
        (HEADER + "O: a identity\n", 5, "'identity' needs a square matrix"),
        (HEADER + "start: nowhere\n", 5, "unknown state"),
        (HEADER + "T: * identity\nT: a : left\n0.5 0.4 0\nO: * uniform\n", 6, "sums to 0.9"),
        ("discount: 2\n", 1, "discount must lie in [0, 1]"),
        ("discount: 0.9\nstates: a a\n", 2, "lists 'a' twice"),
    ],
)
def test_malformed_file_names_the_line(text, line, fragment):
    with pytest.raises(CassandraFormatError) as err:
        parse_pomdp(text, source="bad.pomdp")
    assert err.value.line == line, str(err.value)
    assert fragment in str(err.value)
    assert f"bad.pomdp:line {line}:" in str(err.value)


def test_missing_parts_are_refused():
    with pytest.raises(CassandraFormatError, match="no 'discount:'"):
        parse_pomdp("states: 2\nactions: 1\nobservations: 1\nT: * identity\nO: * uniform\n")
    with pytest.raises(CassandraFormatError, match=r"O row .* no probability mass"):
        parse_pomdp(HEADER + "T: * identity\n")


def test_dense_and_sparse_forms_agree():
    d = read_pomdp(DATA / "matrix_forms.pomdp", form="dense").model
    s = read_pomdp(DATA / "matrix_forms.pomdp", form="sparse").model
    np.testing.assert_array_equal(s.to_dense().T, d.T)
    np.testing.assert_array_equal(s.to_dense().O, d.O)
    np.testing.assert_array_equal(s.to_dense().R, d.R)


@pytest.mark.parametrize("name", ["entry_forms.pomdp", "matrix_forms.pomdp"])
def test_tiny_token_windows_parse_the_same(name, monkeypatch):
    """Lines are tokenized a chunk at a time; statements that straddle chunks must not change."""
    from hybridsa.io import cassandra_parser

    ref = read_pomdp(DATA / name)
    monkeypatch.setattr(cassandra_parser._Cursor, "CHUNK_LINES", 1)
    small = read_pomdp(DATA / name)
    for a, b in zip(dense(ref), dense(small)):
        np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(ref.start, small.start)
    with pytest.raises(CassandraFormatError, match="line 9: T matrix: expected 9 numbers, found 5 before 'O'"):
        parse_pomdp(HEADER + "T: a\n1 0 0\n0 1\nO: * uniform\n".replace("O:", "\nO:"))
