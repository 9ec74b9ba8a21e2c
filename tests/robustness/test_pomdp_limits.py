"""The ``.pomdp`` reader's limits: memory priced before it is spent, non-finite numbers, a BOM.

Each test names the defect it guards (the reliability issue's items 1-4).  Sizes are chosen so
that the old code fails the test without endangering the machine (np.eye(5000) is 200 MB, not
the 74.5 GiB of the original report).
"""

import time
import tracemalloc
import warnings

import numpy as np
import pytest

from hybridsa.io import CassandraFormatError, cassandra_resolve, parse_pomdp, read_pomdp
from hybridsa.io.cassandra_parser import EntryTable
from hybridsa.io.cassandra_resolve import resolve_table

MiB = 2**20


def header(S, A=1, Z=1):
    return f"discount: 0.9\nvalues: reward\nstates: {S}\nactions: {A}\nobservations: {Z}\n"


def peak_of(fn):
    """(result, peak traced bytes) of ``fn()``."""
    tracemalloc.start()
    try:
        out = fn()
        return out, tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()


# ----- item 1: identity / uniform / one-state start never build a dense (S, S) array -----


@pytest.mark.parametrize("body", ["T: * identity\nO: * uniform\n", "start: 7\nT: 0 identity\nO: 0 uniform\n"])
def test_identity_and_start_state_stay_sparse(body):
    # before: np.eye(5000) (200 MB) for 'identity' and for 'start: 7'
    pf, peak = peak_of(lambda: parse_pomdp(header(5000) + body))
    assert pf.model.num_hidden == 5000
    np.testing.assert_array_equal(pf.arrays.T.diagonal(), np.ones(5000))
    assert peak < 40 * MiB, peak


def test_a_100000_state_identity_file_reads_sparse():
    """The module docstring's promise: 10^5 states stay sparse (before: MemoryError, 74.5 GiB)."""
    text = header(100_000) + "T: * identity\nO: * uniform\nR: * : * : * : * -1\n"
    t0 = time.perf_counter()
    pf, peak = peak_of(lambda: parse_pomdp(text))
    assert type(pf.model).__name__ == "SparsePOMDP" and pf.model.T.nnz == 100_000
    assert peak < 200 * MiB, peak
    assert time.perf_counter() - t0 < 10


def test_uniform_matrix_beyond_the_limit_is_refused_before_it_is_built():
    # T: 0 uniform over 20,000 states is 4 * 10^8 entries: refused at its line, in no time
    text = header(20_000) + "T: 0 uniform\nO: 0 uniform\n"
    t0 = time.perf_counter()
    with pytest.raises(CassandraFormatError, match=r"line 6: 400000000 T/O entries .* over the reader's limit") as err:
        parse_pomdp(text, source="u.pomdp")
    assert err.value.text == "T: 0 uniform" and "u.pomdp" in str(err.value)
    assert time.perf_counter() - t0 < 2


def test_matrix_numbers_are_not_allocated_before_they_are_read():
    # a (10^5, 10^5) matrix announced, two numbers given: before, np.empty(10^10) (74.5 GiB)
    text = header(100_000) + "T: 0\n1 0\n"
    _, peak = peak_of(
        lambda: pytest.raises(CassandraFormatError, parse_pomdp, text).match("expected 10000000000 numbers, found 2")
    )
    assert peak < 100 * MiB, peak


def test_explicit_dense_form_is_priced():
    text = header(3000) + "T: * identity\nO: * uniform\n"
    assert parse_pomdp(text, form="dense").model.T.shape == (1, 3000, 1, 1, 3000)  # 360 MB estimate: fine
    with pytest.raises(CassandraFormatError, match=r"form='dense' .* over the reader's limit .*form='sparse'"):
        parse_pomdp(text, form="dense", max_bytes=100 * MiB)


def test_expected_reward_in_chunks_equals_all_at_once(monkeypatch):
    """R is expected over outcome cells a chunk at a time (a dense T x O has billions)."""
    text = header(40, 3, 5) + (
        "T: * uniform\nT: 1 : 3\n0.5 0.5" + " 0" * 38 + "\nO: * uniform\nO: 2 : 7 : 1 0.6\n"
        "O: 2 : 7 : 0 0.4\nO: 2 : 7 : 2 0\nO: 2 : 7 : 3 0\nO: 2 : 7 : 4 0\n"
        "R: * : * : * : * 2\nR: 1 : * : 0 : * -7\nR: 2 : * : 7 : 1 11\nR: 0 : 3 : * : 4 5\n"
    )
    whole = parse_pomdp(text).arrays.R
    monkeypatch.setattr(cassandra_resolve, "CELL_CHUNK", 7)
    chunked = parse_pomdp(text).arrays.R
    np.testing.assert_allclose(chunked, whole, rtol=0, atol=1e-12)
    assert whole[0, 1] == pytest.approx(2 + (-7 - 2) / 40)  # lands in 0 w.p. 1/40
    assert whole[3, 1] == pytest.approx(0.5 * -7 + 0.5 * 2)  # T: 1 : 3 row: half to state 0


# ----- item 2: declared counts are priced before anything is allocated -----


@pytest.mark.parametrize(
    "decl, line",
    [
        ("states: 100000000\nactions: 1\nobservations: 1\n", 3),
        ("states: 2\nactions: 1\nobservations: 100000000\n", 5),
        ("states: 100000\nactions: 100000\n", 4),  # the (S, A) rows, not the names, are too many
        ("states: 99999999999999999999999999999999999999999\n", 3),
    ],
)
def test_huge_declared_counts_are_refused_at_once(decl, line):
    t0 = time.perf_counter()
    with pytest.raises(
        CassandraFormatError,
        match=r"is too large: .* would need about .*GiB, over the reader's "
        r"limit of 4 GiB",
    ) as err:
        parse_pomdp("discount: 0.9\nvalues: reward\n" + decl, source="big.pomdp")
    assert err.value.line == line and err.value.text == decl.splitlines()[line - 3]
    assert time.perf_counter() - t0 < 1  # before: 12-26 s, then a bare MemoryError at 5.3 GB


def test_the_limit_is_a_parameter():
    from hybridsa.io.cassandra_limits import MAX_BYTES

    text = header(5000) + "T: * identity\nO: * uniform\n"
    assert MAX_BYTES == 4 * 2**30
    parse_pomdp(text)
    with pytest.raises(CassandraFormatError, match=r"'states: 5000' is too large"):
        parse_pomdp(text, max_bytes=1 * MiB)


# ----- item 3: non-finite numbers are refused with their line; a NaN in O is reported as O -----

BASE = header(2, 1, 2)


@pytest.mark.parametrize(
    "body, line, fragment",
    [
        ("start: 0.5 -nan\nT: * identity\nO: * uniform\n", 6, "'start:' vector: '-nan' is not a finite number"),
        ("start: 0.5 nan\nT: * identity\nO: * uniform\n", 6, "'start:' vector: 'nan' is not a finite number"),
        ("T: * identity\nO: *\n-nan 1.0\n0.5 0.5\nR: * : * : * : * 1\n", 8, "O matrix: '-nan' is not a finite"),
        ("T: * identity\nO: * : 0\n+nan 1.0\n", 8, "O row: '+nan' is not a finite number"),
        ("T: * : 0\n+inf 0\nO: * uniform\n", 7, "T row: '+inf' is not a finite number"),
        ("T: 0 : 0 : 0 nan\nO: * uniform\n", 6, "T probability 'nan' is not a finite number"),
        ("T: * identity\nO: * uniform\nR: * : 0 : 0 : 0 inf\n", 8, "the reward 'inf' is not a finite number"),
        ("T: * identity\nO: * uniform\nR: * : 0 : 0 : 0 1e400\n", 8, "the reward '1e400' is not a finite"),
        ("T: * identity\nO: * uniform\nR: * : 0 : 0\n-nan 1\n", 9, "R row: '-nan' is not a finite number"),
    ],
)
def test_non_finite_numbers_are_refused_with_their_line(body, line, fragment):
    with pytest.raises(CassandraFormatError) as err:
        parse_pomdp(BASE + body, source="nan.pomdp")
    assert err.value.line == line, str(err.value)
    assert fragment in str(err.value)


def test_nan_discount_is_refused():
    with pytest.raises(CassandraFormatError, match="line 1: the discount 'nan' is not a finite number"):
        parse_pomdp("discount: nan\n")


def test_a_nan_row_sum_is_reported_as_its_table():
    """Defence in depth: ``|nan - 1| > tol`` is False, so a NaN row used to pass the row check."""
    t = EntryTable(1, 2, 2)
    for s, c, v in ((0, 0, 1.0), (1, 0, float("nan"))):
        t.a.append(0)
        t.s.append(s)
        t.c.append(c)
        t.v.append(v)
        t.seq.append(1)
        t.line.append(3)
    with pytest.raises(CassandraFormatError, match=r"O row \(0, 1\) sums to nan"):
        resolve_table(t, "O", lambda a, s: f"({a}, {s})", 1e-5, "", ["", "", "O: 0 : 1 : 0 nan"])


def test_an_overflowing_expected_reward_names_its_row():
    text = header(2) + "T: * uniform\nO: * uniform\nR: * : 0 : 0 : * 1e308\nR: * : 0 : 1 : * -1e308\n"
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no numpy overflow warning on the way
        with pytest.raises(CassandraFormatError, match=r"expected reward of \(action 0, state 0\) is not finite"):
            parse_pomdp(text)


# ----- item 4: a leading UTF-8 byte-order mark -----


def test_a_utf8_bom_is_accepted(tmp_path):
    text = BASE + "T: * identity\nO: * uniform\nR: * : * : * : * 3\n"
    assert parse_pomdp("\ufeff" + text).model.R.tolist() == [[[3.0], [3.0]]]
    path = tmp_path / "bom.pomdp"
    path.write_text(text, encoding="utf-8-sig")  # as Windows Notepad saves it
    assert read_pomdp(path).names["hidden"] == ["0", "1"]
    with pytest.raises(CassandraFormatError, match="line 1: expected a statement"):
        parse_pomdp("x\ufeff" + text)  # only a leading mark is dropped


# ----- tokens str.isdigit() takes but int() does not (found by the fuzz suite) -----


@pytest.mark.parametrize("token", ["\u00b2", "1\u00b2", "9" * 5000])
def test_odd_digit_tokens_are_format_errors(token):
    with pytest.raises(CassandraFormatError, match="line 6"):
        parse_pomdp(BASE + f"T: 0 : {token} : 0 1\nO: * uniform\n")


def test_reward_pattern_keys_that_would_wrap_int64_are_refused():
    """(a, s, s', o) patterns are matched by one int64 key: beyond 2**63 it would wrap silently."""
    import scipy.sparse as sp

    from hybridsa.io.cassandra_parser import RewardTable
    from hybridsa.io.cassandra_resolve import expected_reward

    R = RewardTable()
    R.add(-1, -1, -1, -1, 1.0, 1, 1)
    one = sp.csr_matrix(np.ones((1, 1)))
    assert expected_reward(R, one, one, 1, 1, 1).tolist() == [[1.0]]
    with pytest.raises(CassandraFormatError, match="exceed 64-bit keys"):
        expected_reward(R, one, one, 3_000_000, 1, 3_000_000)  # only the sizes matter here
