"""Resolve a :class:`ParsedPOMDP`'s assignments into sparse arrays: later lines win, rows checked.

Everything is vectorised over the assignments, so a file with 10^5 states and a few million
entries resolves in seconds and never allocates a dense (S, A, S) array:

* T and O: each entry carries the sequence number of its line.  An entry survives if it is
  newer than the last *wipe* of its row (a row/matrix line or a ``*`` column), and among the
  survivors of one (row, column) the newest wins.
* R: ``R: a : s : s' : o r`` is a reward on the full outcome; the model needs its expectation
  ``R(s, a) = sum_{s', o} T(s' | s, a) O(o | a, s') r(a, s, s', o)``, where r is given by the
  newest line whose pattern (with ``*``) matches.  Only the outcome cells with positive
  probability are visited: 16 wildcard patterns, one sorted-key lookup each.

Row-sum tolerance follows pomdp-solve: rows within ``tolerance`` (default 1e-5) of 1 are
renormalised, with one warning that counts them; rows further off are refused, naming the row and
the last line that set it.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from hybridsa.io.cassandra_parser import WILD, EntryTable, ParsedPOMDP, RewardTable
from hybridsa.io.cassandra_tokens import CassandraFormatError

DEFAULT_TOLERANCE = 1e-5  # pomdp-solve's acceptance; published files carry 6 decimals
SILENT_TOLERANCE = 1e-9  # below this a renormalisation is rounding noise, not worth a warning


@dataclass
class ResolvedPOMDP:
    """A standard POMDP as sparse arrays.

    Attributes:
        T: CSR (S*A, S), row ``s * A + a``: P(s' | s, a).
        O: CSR (A*S, Z), row ``a * S + s'``: P(o | a, s').
        R: (S, A) expected immediate reward (costs already negated).
        start: (S,) initial distribution.
        discount, names (dict with "hidden", "actions", "observations"), values ("reward"/"cost").
    """

    T: sp.csr_matrix
    O: sp.csr_matrix
    R: np.ndarray
    start: np.ndarray
    discount: float
    names: dict
    values: str
    named: dict


def _entry_arrays(table: EntryTable):
    parts = [
        tuple(
            np.frombuffer(getattr(table, k), dtype=float if k == "v" else np.int64)
            for k in ("a", "s", "c", "v", "seq", "line")
        )
    ]
    for a, s, c, v, seq, line in table.chunks:
        n = len(a)
        parts.append(
            (
                a.astype(np.int64),
                s.astype(np.int64),
                c.astype(np.int64),
                v.astype(float),
                np.full(n, seq, dtype=np.int64),
                np.full(n, line, dtype=np.int64),
            )
        )
    return [np.concatenate([p[k] for p in parts]) for k in range(6)]


def _wipe_table(table: EntryTable) -> np.ndarray:
    """(A, S) sequence number of the last wipe of each row (-1: never wiped)."""
    W = np.full((table.num_rows_a, table.num_rows_s), -1, dtype=np.int64)
    for seq, a, s in table.wipes:  # in file order, so a later wipe simply overwrites
        W[slice(None) if a == WILD else a, slice(None) if s == WILD else s] = seq
    return W


def resolve_table(table: EntryTable, what: str, row_label, tolerance: float, source: str, lines: list):
    """Resolve T or O into CSR with rows ``a * S + s`` (checked and renormalised).

    Args:
        table: the raw assignments.
        what: "T" or "O" (for messages).
        row_label: ``(a, s) -> str`` naming a row in the file's own names.
        tolerance: the largest accepted |row sum - 1|.

    Returns:
        CSR of shape (A * S, C).

    Raises:
        CassandraFormatError: for a row that sums outside 1 +- tolerance (or that no line sets).
    """
    A, S, C = table.num_rows_a, table.num_rows_s, table.num_cols
    a, s, c, v, seq, line = _entry_arrays(table)
    if table.wipes:
        keep = seq >= _wipe_table(table)[a, s]  # a line wipes its rows, then sets them
        a, s, c, v, seq, line = (arr[keep] for arr in (a, s, c, v, seq, line))
    row = a * S + s
    key = row * C + c
    order = np.lexsort((seq, key))
    key, row, c, v, line = key[order], row[order], c[order], v[order], line[order]
    last = np.ones(len(key), dtype=bool)
    last[:-1] = key[1:] != key[:-1]  # the newest assignment of each (row, column)
    row, c, v, line = row[last], c[last], v[last], line[last]
    sums = np.bincount(row, weights=v, minlength=A * S)
    off = np.abs(sums - 1.0)
    bad = np.flatnonzero(~(off <= tolerance))  # not "off > tolerance": a NaN sum must fail too
    if len(bad):
        r = int(bad[0])
        ra, rs = divmod(r, S)
        mine = line[row == r]
        if len(mine) == 0:
            raise CassandraFormatError(
                f"{what} row {row_label(ra, rs)} has no probability mass (no line sets it){_more(len(bad))}",
                source=source,
            )
        ln = int(mine.max())
        raise CassandraFormatError(
            f"{what} row {row_label(ra, rs)} sums to {float(sums[r])!r}, not 1 (off by {sums[r] - 1:+.3g}; "
            f"tolerance {tolerance:g}){_more(len(bad))}",
            ln,
            lines[ln - 1].strip(),
            source,
        )
    noisy = np.flatnonzero(off > SILENT_TOLERANCE)
    if len(noisy):
        r = int(noisy[np.argmax(off[noisy])])
        warnings.warn(
            f"{source or 'pomdp file'}: renormalised {len(noisy)} {what} row(s) that sum to 1 "
            f"within the tolerance {tolerance:g}; the worst, {row_label(*divmod(r, S))}, sums to "
            f"{float(sums[r])!r}",
            stacklevel=4,
        )
    nz = v != 0.0
    row, c, v = row[nz], c[nz], v[nz]
    # Renormalise only rows off by more than rounding noise, so that a file written by
    # format_pomdp (repr floats) reads back bit for bit.
    fix = np.abs(sums - 1.0) > 1e-12
    v = np.where(fix[row], v / np.where(fix, sums, 1.0)[row], v)
    return sp.csr_matrix((v, (row, c)), shape=(A * S, C))


def _more(n: int) -> str:
    return f" ({n - 1} more such rows)" if n > 1 else ""


CELL_CHUNK = 1 << 20  # outcome cells (s, a, s', o) expanded at once: ~30 MiB, whatever the model's size


def _pattern_tables(R: RewardTable, dims: np.ndarray) -> list:
    """Per wildcard mask (which of a, s, s', o are ``*``): the newest value of each pattern.

    Returns:
        ``[(wild flags (4,), sorted keys, their sequence numbers, their values), ...]``.
    """
    pats = np.stack([np.frombuffer(getattr(R, k), dtype=np.int64) for k in ("a", "s", "s2", "o")], axis=1)
    pseq, pval = np.frombuffer(R.seq, dtype=np.int64), np.frombuffer(R.v, dtype=float)
    pmask = (pats == WILD) @ np.array([8, 4, 2, 1])
    tables = []
    for m in np.unique(pmask):
        sel = pmask == m
        keys = _encode(dims, *(pats[sel, k] for k in range(4)))
        order = np.lexsort((pseq[sel], keys))
        keys, sq, vl = keys[order], pseq[sel][order], pval[sel][order]
        last = np.ones(len(keys), dtype=bool)
        last[:-1] = keys[1:] != keys[:-1]  # the newest line of each pattern
        tables.append(([(m >> (3 - k)) & 1 for k in range(4)], keys[last], sq[last], vl[last]))
    return tables


def _encode(dims, a_, s_, s2_, o_):
    return (((a_ + 1) * dims[1] + (s_ + 1)) * dims[2] + (s2_ + 1)) * dims[3] + (o_ + 1)


def _cell_rewards(tables: list, dims: np.ndarray, cells: tuple) -> np.ndarray:
    """The reward of each outcome cell ``(a, s, s', o)`` (arrays (n,)): the newest matching pattern's."""
    n = len(cells[0])
    best_seq = np.full(n, -1, dtype=np.int64)
    best_val = np.zeros(n)
    for wild, keys, sq, vl in tables:
        ck = _encode(dims, *(np.full(n, WILD) if wild[k] else cells[k] for k in range(4)))
        j = np.minimum(np.searchsorted(keys, ck), len(keys) - 1)
        newer = (keys[j] == ck) & (sq[j] > best_seq)
        best_seq[newer], best_val[newer] = sq[j][newer], vl[j][newer]
    return best_val


def expected_reward(R: RewardTable, T: sp.csr_matrix, O: sp.csr_matrix, S: int, A: int, Z: int) -> np.ndarray:
    """``R(s, a) = sum_{s', o} T O r`` with r from the newest matching ``R:`` pattern; shape (S, A).

    The outcome cells (one per non-zero T entry and non-zero O entry of its end state) are
    expanded :data:`CELL_CHUNK` at a time: a dense T and O of a few thousand states have
    billions of them, which must cost time, not memory.
    """
    if not len(R):
        return np.zeros((S, A))
    Tc = T.tocoo()  # CSR order: row by row, so a row's cells come in order across chunks
    trow, s2, pt = Tc.row.astype(np.int64), Tc.col.astype(np.int64), Tc.data
    s, a = np.divmod(trow, A)
    orow = a * S + s2
    cnt = np.diff(O.indptr)[orow]
    dims = np.array([A + 1, S + 1, S + 1, Z + 1], dtype=np.int64)
    if (A + 1) * (S + 1) * (S + 1) * (Z + 1) >= 2**63:  # Python ints: the product itself cannot wrap
        raise CassandraFormatError(
            f"R lines over {S} states, {A} actions and {Z} observations: the (a, s, s', o) "
            f"patterns exceed 64-bit keys (the reader supports S * S * A * Z < 2**63)"
        )
    tables = _pattern_tables(R, dims)
    # R = ref + sum p (r - ref) with ref = the row's first cell value: exact (no rounding from
    # sum p != 1) when a row's reward does not depend on (s', o), the usual case.
    ref = np.zeros(S * A)
    has_ref = np.zeros(S * A, dtype=bool)
    acc = np.zeros(S * A)
    ends = np.cumsum(cnt)
    lo = 0
    while lo < len(trow):
        # T entries [lo, hi) whose cells fit in one chunk (at least one entry, however many cells)
        hi = max(int(np.searchsorted(ends, (ends[lo - 1] if lo else 0) + CELL_CHUNK, side="right")), lo + 1)
        c = cnt[lo:hi]
        rep = np.repeat(np.arange(lo, hi), c)
        offs = np.arange(len(rep)) - np.repeat(np.cumsum(c) - c, c)
        pos = np.repeat(O.indptr[orow[lo:hi]], c) + offs
        cs, ca, cs2 = s[rep], a[rep], s2[rep]
        val = _cell_rewards(tables, dims, (ca, cs, cs2, O.indices[pos].astype(np.int64)))
        row = cs * A + ca
        first = np.flatnonzero(~has_ref[row])
        if len(first):  # rows that start in this chunk: reversed so that the first cell writes last
            ref[row[first[::-1]]] = val[first[::-1]]
            has_ref[row[first]] = True
        acc += np.bincount(row, weights=pt[rep] * O.data[pos] * (val - ref[row]), minlength=S * A)
        lo = hi
    return (ref + acc).reshape(S, A)


def _check_rewards(R: np.ndarray, parsed: ParsedPOMDP, st: list, ac: list) -> None:
    """Refuse an expected reward that overflowed (each ``R:`` value is finite, their mix may not be)."""
    bad = np.argwhere(~np.isfinite(R))
    if len(bad):
        x, a = (int(i) for i in bad[0])
        raise CassandraFormatError(
            f"the expected reward of (action {ac[a]}, state {st[x]}) is not finite "
            f"({float(R[x, a])!r}): its R values are too large to combine",
            source=parsed.source,
        )


def resolve(parsed: ParsedPOMDP, tolerance: float = DEFAULT_TOLERANCE) -> ResolvedPOMDP:
    """Turn raw assignments into checked sparse arrays (see the module docstring).

    Args:
        parsed: the output of :func:`hybridsa.io.cassandra_parser.parse_pomdp_text`.
        tolerance: rows within this of 1 are renormalised (with a warning); others are refused.

    Raises:
        CassandraFormatError: naming the row (in the file's names) and the line.
    """
    if not tolerance >= 0:
        raise ValueError(f"tolerance must be >= 0, got {tolerance}")
    st, ac, ob = parsed.states, parsed.actions, parsed.observations
    S, A, Z = len(st), len(ac), len(ob)
    src, lines = parsed.source, parsed.lines
    O = resolve_table(parsed.O, "O", lambda a, s2: f"(action {ac[a]}, end state {st[s2]})", tolerance, src, lines)
    Tas = resolve_table(parsed.T, "T", lambda a, s: f"(action {ac[a]}, state {st[s]})", tolerance, src, lines)
    # rows a * S + s  ->  s * A + a: the model samples by (state, action)
    perm = (np.arange(S * A) % S) * A + np.arange(S * A) // S  # new row of old row a*S+s
    Tc = Tas.tocoo()
    T = sp.csr_matrix((Tc.data, (perm[Tc.row], Tc.col)), shape=(S * A, S))
    with np.errstate(over="ignore", invalid="ignore"):  # overflow is reported below, by row
        R = expected_reward(parsed.R, T, O, S, A, Z)
    _check_rewards(R, parsed, st, ac)
    if parsed.values == "cost":
        R = -R
    start = np.full(S, 1.0 / S) if parsed.start is None else np.asarray(parsed.start, dtype=float)
    dev = abs(start.sum() - 1.0)
    if dev > tolerance:
        ln = parsed.start_line
        raise CassandraFormatError(
            f"the start distribution sums to {start.sum()!r}, not 1 (tolerance {tolerance:g})",
            ln,
            lines[ln - 1].strip() if ln else "",
            src,
        )
    if dev > SILENT_TOLERANCE:
        warnings.warn(f"{src or 'pomdp file'}: renormalised the start distribution (sum {start.sum()!r})", stacklevel=3)
    if dev > 1e-12:
        start = start / start.sum()
    names = {"hidden": list(st), "actions": list(ac), "observations": list(ob)}
    return ResolvedPOMDP(T, O, R, start, parsed.discount, names, parsed.values, dict(parsed.named))
