"""Fuzzing the ``.pomdp`` reader (reliability issue, item 7).

Property: any text either parses to a valid model (rows sum to 1, finite rewards, a start
distribution that ``prior()`` accepts) or raises the reader's own CassandraFormatError with a
line number; never another exception type, a numpy warning, a hang or a memory blow-up.  The
texts are token soups over the format's vocabulary (odd numbers and digits included) and random
edits of valid files, so both the statement dispatch and the deep resolve paths are reached.
"""

import time
import tracemalloc
import warnings
from pathlib import Path

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hybridsa.io import CassandraFormatError, PomdpFile, bundled, parse_pomdp
from hybridsa.io.cassandra import build_model

MiB = 2**20
LIMIT = 64 * MiB  # the fuzz's max_bytes: any file within it must stay well within memory
DATA = Path(__file__).parent.parent / "io" / "data"

VOCAB = [
    "discount:",
    "values:",
    "states:",
    "actions:",
    "observations:",
    "start:",
    "start",
    "include",
    "exclude",
    "T:",
    "O:",
    "R:",
    "T",
    "O",
    "R",
    ":",
    "*",
    "uniform",
    "identity",
    "reset",
    "reward",
    "cost",
    "a",
    "b",
    "left",
    "mid",
    "s0",
    "0",
    "1",
    "2",
    "3",
    "0.5",
    "0.25",
    "1.0",
    "0.0",
    "-1",
    "10",
    "1e-320",
    "1e400",
    "nan",
    "-nan",
    "+nan",
    "inf",
    "-inf",
    "+inf",
    "99999999",
    "100000000000",
    "20000",
    "9" * 30,
    "\u00b2",
    "1\u00b2",
    "\u0661",
    "0x1",
    "1_0",
    "#",
    "\ufeff",
    "\x00",
    "\u2028",
    "-",
    ".",
    "+",
    "1e5",
]

# tokens that float() / str.isdigit() accept but the format must not (half of all replacements)
ODD = [
    "-nan",
    "+nan",
    "nan",
    "inf",
    "-inf",
    "1e400",
    "-1e400",
    "\u00b2",
    "1\u00b2",
    "\u0661",
    "9" * 30,
    "9" * 5000,
    "-0",
    "1e-320",
    "99999999",
    "*",
    "1_0",
]
TOKEN = st.one_of(st.sampled_from(VOCAB), st.sampled_from(ODD))

BASES = [
    bundled("tiger.pomdp").read_text(),
    (DATA / "entry_forms.pomdp").read_text(),
    (DATA / "matrix_forms.pomdp").read_text(),
    (
        "discount: 0.9\nstates: 3\nactions: 2\nobservations: 2\nstart: 0\nT: * identity\nT: 1 : 0\n0 0.5 0.5\n"
        "O: * uniform\nR: * : * : * : * -1\nR: 1 : 0 : 2 : 1 5\n"
    ),
]

FUZZ = settings(max_examples=500, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def check_reads_or_refuses(text: str, dense: bool = True) -> None:
    """The fuzz property (see the module docstring).

    The parse runs under tracemalloc in the sparse form (memory); the "auto" model, which may
    be a dense TabularPOMDP, is then built without it (tracemalloc slows its per-row Python
    ~15x) and timed.
    """
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=".*renormalised", category=UserWarning)
        warnings.simplefilter("error", RuntimeWarning)  # NaN or overflow arithmetic is a bug here
        t0 = time.perf_counter()
        tracemalloc.start()
        try:
            pf = parse_pomdp(text, form="sparse", max_bytes=LIMIT)
        except CassandraFormatError as err:
            assert isinstance(err.line, int) and err.line >= 0
            if err.line:
                assert f"line {err.line}:" in str(err)
            return
        finally:
            peak = tracemalloc.get_traced_memory()[1]
            tracemalloc.stop()
            assert peak < 4 * LIMIT, f"peak {peak / MiB:.0f} MiB"
            assert time.perf_counter() - t0 < 5.0
        check_valid(pf)
        if dense:
            t0 = time.perf_counter()
            check_valid(
                PomdpFile(build_model(pf.arrays, "auto", max_bytes=LIMIT), pf.start, pf.names, pf.values, pf.arrays)
            )
            assert time.perf_counter() - t0 < 5.0


def check_valid(pf) -> None:
    res = pf.arrays
    for M in (res.T, res.O):
        assert np.all(np.isfinite(M.data)) and np.all((M.data >= 0) & (M.data <= 1))
        np.testing.assert_allclose(np.asarray(M.sum(axis=1)).ravel(), 1.0, atol=1e-9)
    assert np.all(np.isfinite(res.R)) and 0.0 <= res.discount <= 1.0
    assert np.all(np.isfinite(pf.start)) and abs(pf.start.sum() - 1.0) < 1e-9
    pf.prior()  # the start distribution is a belief the model accepts
    assert pf.model.num_hidden == len(pf.start)


@FUZZ
@given(st.lists(st.lists(st.sampled_from(VOCAB), max_size=8).map(" ".join), max_size=25).map("\n".join))
def test_token_soup(text):
    check_reads_or_refuses(text)


@st.composite
def edited(draw):
    """A valid file with one to four random edits: tokens replaced, dropped or inserted, lines
    duplicated, swapped or dropped, characters inserted, the file truncated."""
    lines = draw(st.sampled_from(BASES)).splitlines()
    for _ in range(draw(st.integers(1, 4))):
        if not lines:
            break
        i = draw(st.integers(0, len(lines) - 1))
        op = draw(st.sampled_from(["token", "drop_token", "insert_token", "dup", "swap", "drop", "char", "truncate"]))
        toks = lines[i].split()
        if op in ("token", "drop_token") and toks:
            k = draw(st.integers(0, len(toks) - 1))
            toks[k : k + 1] = [draw(TOKEN)] if op == "token" else []
            lines[i] = " ".join(toks)
        elif op == "insert_token":
            toks.insert(draw(st.integers(0, len(toks))), draw(TOKEN))
            lines[i] = " ".join(toks)
        elif op == "dup":
            lines.insert(i, lines[i])
        elif op == "swap":
            j = draw(st.integers(0, len(lines) - 1))
            lines[i], lines[j] = lines[j], lines[i]
        elif op == "drop":
            del lines[i]
        elif op == "char":
            k = draw(st.integers(0, len(lines[i])))
            lines[i] = lines[i][:k] + draw(st.sampled_from(":*#.-+e0 \t\ufeff\u00b2\x00\r")) + lines[i][k:]
        else:
            del lines[i:]
    return "\n".join(lines) + "\n"


@FUZZ
@given(edited())
def test_edited_valid_files(text):
    check_reads_or_refuses(text)


@settings(max_examples=40, deadline=None)
@given(
    S=st.integers(1, 10**9),
    A=st.integers(1, 10**5),
    Z=st.integers(1, 10**9),
    body=st.sampled_from(
        [
            "T: * identity\nO: * uniform\n",
            "T: * uniform\nO: * uniform\n",
            "T: * : * : * 0.5\nO: * : * : 0 1\n",
            "T: 0\n1 0\n",
            "start: 0\n",
        ]
    ),
)
def test_large_declarations_are_refused_or_read_quickly(S, A, Z, body):
    """Declared sizes and wildcard lines are priced before allocation: no size makes the reader
    allocate past its limit or run for long (before: minutes and a MemoryError)."""
    check_reads_or_refuses(f"discount: 0.5\nstates: {S}\nactions: {A}\nobservations: {Z}\n{body}", dense=False)
