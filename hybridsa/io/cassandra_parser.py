"""The grammar of Cassandra's ``.pomdp`` format: tokens -> a :class:`ParsedPOMDP` of raw assignments.

What is covered (pomdp-solve's ``pomdp-file-spec``):

* the preamble ``discount:``, ``values: reward|cost``, ``states:``, ``actions:``,
  ``observations:`` (a count or a list of names) and every ``start`` form: a probability
  vector, ``uniform``, one state (name or index), ``start include: ...`` and
  ``start exclude: ...`` (uniform over the listed / the other states);
* ``T:`` and ``O:`` in the entry form (``T: a : s : s' p``), the row form (``T: a : s`` then a
  row, ``uniform`` or ``reset``) and the matrix form (``T: a`` then a matrix, ``identity`` or
  ``uniform``); ``O:`` likewise over (a, s', o);
* ``R: a : s : s' : o r`` and its row (``R: a : s : s'`` then one value per observation) and
  matrix (``R: a : s`` then an (S', O) matrix) forms;
* ``*`` in any index position.

Nothing is resolved here: each line becomes an assignment stamped with a sequence number, so that
:mod:`hybridsa.io.cassandra_resolve` can apply "a later line overrides an earlier one" without
ever building a dense (A, S, S) array.
"""

from __future__ import annotations

import functools
import math
import re
from array import array
from dataclasses import dataclass, field

import numpy as np

from hybridsa.io.cassandra_limits import MAX_BYTES, PER_ENTRY, model_bytes, over
from hybridsa.io.cassandra_tokens import CassandraFormatError, kind, tokenize_lines

HEADER_KEYS = ("discount", "values", "states", "actions", "observations", "start")
BODY_KEYS = ("T", "O", "R")
STATEMENT_KEYS = frozenset(HEADER_KEYS + BODY_KEYS)
WILD = -1  # index of "*"
_NAME = re.compile(r"[A-Za-z][A-Za-z0-9_\-]*\Z")
_MAX_DIGITS = 18  # a longer count or index is beyond any model's size (see _decimal)
BOM = "\ufeff"
_NON_FINITE = frozenset(("nan", "inf", "infinity"))  # float() takes them; a probability or reward cannot be one


def _decimal(t: str) -> int | None:
    """Token ``t`` as a non-negative integer if it is ASCII digits, else None.

    Not ``t.isdigit()`` then ``int(t)``: ``"²".isdigit()`` is True but ``int("²")`` raises, and
    ``int()`` refuses more than 4300 digits.  Beyond 18 digits the value is capped at 10**18,
    more than any count or index can be (so it is refused as too large or out of range).
    """
    if not (t.isascii() and t.isdigit()):
        return None
    digits = t.lstrip("0")
    return int(digits or "0") if len(digits) <= _MAX_DIGITS else 10**_MAX_DIGITS


@dataclass
class EntryTable:
    """Raw assignments to one probability table, T over (a, s, s') or O over (a, s', o).

    A *row* is ``(a, s)`` (T) or ``(a, s')`` (O); a *column* is ``s'`` (T) or ``o`` (O).
    Scalar entries are kept in typed ``array``s (8 bytes an entry, against ~36 in a list; the
    common one-entry line costs no numpy call);
    wildcard or matrix lines add array chunks.  A ``wipe`` ``(seq, a, s)`` (with -1 for ``*``)
    zeroes whole rows as of ``seq``: a row or matrix line sets every column, zeros included.
    """

    num_rows_a: int
    num_rows_s: int
    num_cols: int
    a: array = field(default_factory=lambda: array("q"))
    s: array = field(default_factory=lambda: array("q"))
    c: array = field(default_factory=lambda: array("q"))
    v: array = field(default_factory=lambda: array("d"))
    seq: array = field(default_factory=lambda: array("q"))
    line: array = field(default_factory=lambda: array("q"))
    chunks: list = field(default_factory=list)
    wipes: list = field(default_factory=list)


@dataclass
class RewardTable:
    """Raw ``R:`` assignments: pattern ``(a, s, s', o)`` (-1 for ``*``), value, sequence, line."""

    a: array = field(default_factory=lambda: array("q"))
    s: array = field(default_factory=lambda: array("q"))
    s2: array = field(default_factory=lambda: array("q"))
    o: array = field(default_factory=lambda: array("q"))
    v: array = field(default_factory=lambda: array("d"))
    seq: array = field(default_factory=lambda: array("q"))
    line: array = field(default_factory=lambda: array("q"))

    def add(self, a: int, s: int, s2: int, o: int, v: float, seq: int, line: int) -> None:
        self.a.append(a)
        self.s.append(s)
        self.s2.append(s2)
        self.o.append(o)
        self.v.append(v)
        self.seq.append(seq)
        self.line.append(line)

    def __len__(self) -> int:
        return len(self.a)


@dataclass
class ParsedPOMDP:
    """A parsed file before resolution.

    Attributes:
        discount: gamma.
        values: "reward" or "cost".
        states / actions / observations: the names (generated "0", "1", ... for a count).
        named: which of the three were given as names (the writer keeps the choice).
        start: shape (S,), the initial distribution (None: not given, i.e. uniform).
        start_line: the line of the ``start`` statement (0 if absent).
        T, O: :class:`EntryTable`.
        R: :class:`RewardTable` (every ``R:`` assignment, newest wins per pattern).
        lines: the file's lines, for error messages.
        source: the path or label.
    """

    discount: float
    values: str
    states: list
    actions: list
    observations: list
    named: dict
    start: np.ndarray | None
    start_line: int
    T: EntryTable
    O: EntryTable
    R: RewardTable
    lines: list
    source: str = ""


class _Cursor:
    """Position in a window of tokens; a token is referred to by its index ``j`` in the window.

    Lines are tokenized on demand, a few thousand at a time, so a large file never holds all
    its ~3M token strings at once.  Tokens before the current statement are dropped only at a
    statement boundary (:meth:`boundary`), so every index a statement holds stays valid.
    """

    CHUNK_LINES = 8192

    def __init__(self, lines: list[str], source: str):
        self.lines, self.source = lines, source
        self.texts: list[str] = []
        self.nums: list[int] = []
        self.next_line, self.i, self.n = 0, 0, 0

    def _fill(self, need: int) -> None:
        """Append tokens until ``need`` are available from ``i`` (or the file ends)."""
        while self.n - self.i < need and self.next_line < len(self.lines):
            stop = min(self.next_line + self.CHUNK_LINES, len(self.lines))
            texts, nums = tokenize_lines(self.lines, self.next_line, stop)
            self.texts.extend(texts)
            self.nums.extend(nums)
            self.next_line, self.n = stop, len(self.texts)

    def boundary(self) -> None:
        """At a statement start: forget consumed tokens and make sure a few hundred are ready."""
        if self.n - self.i < 256:
            if self.i:
                del self.texts[: self.i], self.nums[: self.i]
                self.n -= self.i
                self.i = 0
            self._fill(4096)

    def more(self) -> bool:
        self._fill(1)
        return self.i < self.n

    def error(self, msg: str, j: int | None = None) -> CassandraFormatError:
        if not self.n:
            return CassandraFormatError(msg, source=self.source)
        j = min(self.i if j is None else j, self.n - 1)
        no = self.nums[j]
        return CassandraFormatError(msg, no, self.lines[no - 1].strip(), self.source)

    def peek(self, k: int = 0) -> str | None:
        j = self.i + k
        if j >= self.n:
            self._fill(k + 1)
        return self.texts[j] if j < self.n else None

    def take(self, what: str) -> int:
        j = self.i
        if j >= self.n:
            self._fill(1)
            if j >= self.n:
                raise self.error(f"file ends where {what} was expected", self.n - 1)
        self.i = j + 1
        return j

    def expect_colon(self, after: str) -> None:
        j = self.take(f"':' after {after}")
        if self.texts[j] != ":":
            raise self.error(f"expected ':' after {after}, got {self.texts[j]!r}", j)

    def at_statement(self) -> bool:
        """Whether the next tokens open a new statement (``key:`` or ``start include:``)."""
        t, nxt = self.peek(), self.peek(1)
        if t is None:
            return True
        if nxt is None:
            return False
        if nxt == ":" and t in STATEMENT_KEYS:
            return True
        return t == "start" and nxt in ("include", "exclude")

    def number(self, what: str) -> float:
        """The next token as a finite float (``nan``, ``-nan``, ``inf``, ``1e400`` are refused)."""
        j = self.take(what)
        try:
            v = float(self.texts[j])
        except ValueError:
            raise self.error(f"expected {what} (a number), got {self.texts[j]!r}", j) from None
        if not math.isfinite(v):
            raise self.error(f"{what} {self.texts[j]!r} is not a finite number", j)
        return v

    def numbers(self, n: int, what: str, first: int) -> np.ndarray:
        """Exactly ``n`` finite numbers (a row or matrix, over any number of lines), shape (n,).

        Grown as they are read, not allocated up front: ``n`` comes from the declared sizes, so
        a 100-byte file could otherwise ask for an (S, S) matrix it never spells out.
        """
        out = array("d")
        for k in range(n):
            j = self.i
            t = self.texts[j] if j < self.n else self.peek()
            if t is None or kind(t) != "num":
                if t is not None and t.lower() in _NON_FINITE:
                    raise self.error(f"{what}: {t!r} is not a finite number", j)
                got = "the end of the file" if t is None else repr(t)
                raise self.error(f"{what}: expected {n} numbers, found {k} before {got}", first if t is None else j)
            try:
                v = float(t)
            except ValueError:
                raise self.error(f"{what}: {t!r} is not a number", j) from None
            if not math.isfinite(v):  # "-nan" and "+inf" start like numbers and float() takes them
                raise self.error(f"{what}: {t!r} is not a finite number", j)
            out.append(v)
            self.i = j + 1
        return np.array(out, dtype=float)


def _names_or_count(cur: _Cursor, key: str, check) -> tuple[list, bool]:
    """The names of a ``states:``/``actions:``/``observations:`` declaration, and whether named.

    ``check(n, j)`` prices ``n`` members declared at token ``j`` and raises if they are too
    many; for a count it runs before the ``n`` generated names are built.
    """
    t = cur.peek()
    if t is not None and kind(t) == "num":
        j = cur.take("a count")
        n = _decimal(t)
        if n is None or n < 1:
            raise cur.error(f"'{key}:' needs a positive integer count or a list of names, got {t!r}", j)
        check(n, j)
        return [str(k) for k in range(n)], False
    names: list = []
    j = cur.i
    while not cur.at_statement():
        j = cur.take("a name")
        t = cur.texts[j]
        if not _NAME.match(t):
            raise cur.error(f"'{key}:' names must be a letter then letters, digits, '_' or '-', got {t!r}", j)
        names.append(t)
    if not names:
        raise cur.error(f"'{key}:' is empty (give a count or names)", j)
    if len(set(names)) != len(names):
        seen: set = set()
        dup = next(n for n in names if n in seen or seen.add(n))
        raise cur.error(f"'{key}:' lists {dup!r} twice", j)
    check(len(names), j)
    return names, True


def _one_hot(n: int, i: int) -> np.ndarray:
    """Shape (n,): 1 at ``i`` (not ``np.eye(n)[i]``, which builds n x n floats: 3.2 GB at 20,000 states)."""
    v = np.zeros(n)
    v[i] = 1.0
    return v


class _Parser:
    def __init__(self, text: str, source: str, max_bytes: int = MAX_BYTES):
        self.cur = _Cursor(text.splitlines(), source)
        self.source = source
        self.max_bytes = max_bytes
        self.entries = 0  # T/O assignments made by wildcard, row and matrix lines (charged to max_bytes)
        self.max_entries = 0  # set from the declared sizes at the first T/O/R line
        self.discount = None
        self.values = "reward"
        self.sets: dict = {}
        self.named: dict = {}
        self.index: dict = {}
        self.start = None
        self.start_line = 0
        self.seq = 0
        self.T = self.O = None
        self.R = RewardTable()

    # ----- index resolution -----
    def _idx(self, j: int, kind_: str, allow_wild: bool = True) -> int:
        """A state/action/observation index from a name, an integer or ``*`` (-1)."""
        t = self.cur.texts[j]
        got = self.index[kind_].get(t)  # names first: they are the common case
        if got is not None:
            return got
        if t == "*":
            if not allow_wild:
                raise self.cur.error(f"'*' is not allowed here (a {kind_[:-1]} is needed)", j)
            return WILD
        n = len(self.sets[kind_])
        i = _decimal(t)
        if i is not None:
            if i >= n:
                raise self.cur.error(f"{kind_[:-1]} index {t!r} is not in 0..{n - 1}", j)
            return i
        if kind(t) == "name":
            raise self.cur.error(f"unknown {kind_[:-1]} {t!r}", j)
        raise self.cur.error(f"expected a {kind_[:-1]}, got {t!r}", j)

    def _need_sets(self, j: int) -> None:
        missing = [k for k in ("states", "actions", "observations") if k not in self.sets]
        if missing:
            raise self.cur.error(f"'{self.cur.texts[j]}:' comes before the preamble declares {', '.join(missing)}", j)

    # ----- statements -----
    def parse(self) -> ParsedPOMDP:
        cur = self.cur
        texts = cur.texts
        while True:
            cur.boundary()
            if not cur.more():
                break
            j = cur.take("a statement")
            key = texts[j]
            if key not in STATEMENT_KEYS:
                raise cur.error(f"expected a statement (one of {', '.join(HEADER_KEYS + BODY_KEYS)}), got {key!r}", j)
            if key == "start":
                self._start(j)
                continue
            if self.T is not None and (
                (key == "R" and self._fast_reward(j)) or ((key == "T" or key == "O") and self._fast_entry(j, key))
            ):
                continue
            cur.expect_colon(f"'{key}'")
            if key == "T" or key == "O" or key == "R":
                if self.T is None:
                    self._need_sets(j)
                    S, A, Z = (len(self.sets[k]) for k in ("states", "actions", "observations"))
                    self.T, self.O = EntryTable(A, S, S), EntryTable(A, S, Z)
                    self.max_entries = self._entry_budget()
                self.seq += 1
                if key == "R":
                    self._R(j)
                else:
                    self._table_line(
                        j, self.T if key == "T" else self.O, "states", "states" if key == "T" else "observations"
                    )
            elif key == "discount":
                self.discount = cur.number("the discount")
                if not 0.0 <= self.discount <= 1.0:
                    raise cur.error(f"discount must lie in [0, 1], got {self.discount}", j)
            elif key == "values":
                v = cur.take("'reward' or 'cost'")
                if texts[v] not in ("reward", "cost"):
                    raise cur.error(f"values must be 'reward' or 'cost', got {texts[v]!r}", v)
                self.values = texts[v]
            else:  # states / actions / observations
                if key in self.sets:
                    raise cur.error(f"'{key}:' is declared twice", j)
                if self.T is not None:
                    raise cur.error(f"'{key}:' must come before the first T/O/R line", j)
                names, named = _names_or_count(cur, key, functools.partial(self._check_sizes, key))
                self.sets[key], self.named[key] = names, named
                # counted sets are indexed by their decimal strings too: one dict lookup per index
                self.index[key] = {nm: k for k, nm in enumerate(names)}
        for k in ("states", "actions", "observations"):
            if k not in self.sets:
                raise CassandraFormatError(f"the file declares no '{k}:'", source=self.source)
        if self.discount is None:
            raise CassandraFormatError("the file declares no 'discount:'", source=self.source)
        if self.T is None:
            raise CassandraFormatError("the file has no T:, O: or R: lines", source=self.source)
        self._charge(0, cur.n - 1)  # the one-entry lines too, before resolve sorts them all
        return ParsedPOMDP(
            self.discount,
            self.values,
            self.sets["states"],
            self.sets["actions"],
            self.sets["observations"],
            self.named,
            self.start,
            self.start_line,
            self.T,
            self.O,
            self.R,
            cur.lines,
            self.source,
        )

    # ----- memory: priced before it is allocated (hybridsa/io/cassandra_limits.py) -----
    def _sizes(self) -> tuple[int, int, int]:
        """(S, A, Z) declared so far; an undeclared set counts as 1."""
        return tuple(len(self.sets[k]) if k in self.sets else 1 for k in ("states", "actions", "observations"))

    def _check_sizes(self, key: str, n: int, j: int) -> None:
        """Refuse ``n`` members of ``key`` (at token ``j``) if the model they imply is too big."""
        sizes = dict(zip(("states", "actions", "observations"), self._sizes()))
        sizes[key] = n
        S, A, Z = sizes.values()
        msg = over(f"{S} states, {A} actions and {Z} observations", model_bytes(S, A, Z), self.max_bytes)
        if msg:
            raise self.cur.error(f"'{key}: {n}' is too large: {msg}", j)

    def _entry_budget(self) -> int:
        """The most T/O entries the declared sizes leave room for (fixed once T/O/R lines begin)."""
        S, A, Z = self._sizes()
        spare = self.max_bytes - model_bytes(S, A, Z)
        return 2 * S * A + max(spare, 0) // PER_ENTRY

    def _charge(self, n: int, j: int) -> None:
        """Book ``n`` more T/O assignments (made by the statement at token ``j``), or refuse them."""
        self.entries += n
        total = self.entries + len(self.T.a) + len(self.O.a)
        if total <= self.max_entries:  # the common case: one comparison per line
            return
        S, A, Z = self._sizes()
        msg = over(
            f"{total} T/O entries over {S} states, {A} actions and {Z} observations",
            model_bytes(S, A, Z, total),
            self.max_bytes,
            "wildcard, 'uniform' and whole-matrix lines expand to one entry per cell",
        )
        if msg:
            raise self.cur.error(msg, j)

    def _fast_entry(self, j: int, key: str) -> bool:
        """``T: a : s : s' p`` / ``O: a : s' : o p`` with no wildcard, parsed in one step.

        Big files are almost all such lines; this skips the general cursor calls.  Anything
        unusual (a wildcard, an unknown name, a bad number) returns False and the general path
        parses the line again, raising its error there.
        """
        if j + 7 >= self.cur.n:
            self.cur._fill(8)
            if j + 7 >= self.cur.n:
                return False
        texts = self.cur.texts
        if texts[j + 1] != ":" or texts[j + 3] != ":" or texts[j + 5] != ":":
            return False
        table = self.T if key == "T" else self.O
        idx = self.index  # every set is indexed by name or decimal string: three dict lookups
        a = idx["actions"].get(texts[j + 2])
        s = idx["states"].get(texts[j + 4])
        c = (idx["states"] if key == "T" else idx["observations"]).get(texts[j + 6])
        if a is None or s is None or c is None:
            return False
        try:
            p = float(texts[j + 7])
        except ValueError:
            return False
        if not 0.0 <= p <= 1.0:
            return False
        self.seq += 1
        table.a.append(a)
        table.s.append(s)
        table.c.append(c)
        table.v.append(p)
        table.seq.append(self.seq)
        table.line.append(self.cur.nums[j])
        self.cur.i = j + 8
        return True

    def _fast_reward(self, j: int) -> bool:
        """``R: a : s : s' : o r`` on one line (``*`` allowed), parsed in one step (else False)."""
        cur = self.cur
        if j + 9 >= cur.n:
            cur._fill(10)
            if j + 9 >= cur.n:
                return False
        t = cur.texts
        if t[j + 1] != ":" or t[j + 3] != ":" or t[j + 5] != ":" or t[j + 7] != ":":
            return False
        idx = self.index
        a = -1 if t[j + 2] == "*" else idx["actions"].get(t[j + 2])
        s = -1 if t[j + 4] == "*" else idx["states"].get(t[j + 4])
        s2 = -1 if t[j + 6] == "*" else idx["states"].get(t[j + 6])
        o = -1 if t[j + 8] == "*" else idx["observations"].get(t[j + 8])
        if a is None or s is None or s2 is None or o is None:
            return False
        try:
            v = float(t[j + 9])
        except ValueError:
            return False
        if not math.isfinite(v):
            return False  # the general path refuses it, naming the line
        self.seq += 1
        self.R.add(a, s, s2, o, v, self.seq, cur.nums[j])
        cur.i = j + 10
        return True

    def _start(self, j0: int) -> None:
        cur = self.cur
        if "states" not in self.sets:
            raise cur.error("'start' comes before 'states:'", j0)
        if self.start is not None:
            raise cur.error("'start' is given twice", j0)
        S = len(self.sets["states"])
        mode = None
        if cur.peek() in ("include", "exclude"):
            mode = cur.texts[cur.take("include/exclude")]
        cur.expect_colon("'start'" if mode is None else f"'start {mode}'")
        self.start_line = cur.nums[j0]
        if mode is not None:
            chosen = []
            while not cur.at_statement():
                chosen.append(self._idx(cur.take("a state"), "states", allow_wild=False))
            if not chosen:
                raise cur.error(f"'start {mode}:' lists no states", j0)
            mask = np.zeros(S, dtype=bool)
            mask[chosen] = True
            if mode == "exclude":
                mask = ~mask
            if not mask.any():
                raise cur.error("'start exclude:' excludes every state", j0)
            self.start = mask / mask.sum()
            return
        first = cur.peek()
        if first is None:
            raise cur.error("'start:' is empty", j0)
        if first == "uniform":
            cur.take("uniform")
            self.start = np.full(S, 1.0 / S)
            return
        if kind(first) == "name":
            self.start = _one_hot(S, self._idx(cur.take("a state"), "states", allow_wild=False))
            return
        # Numbers: a full vector, or (when only one integer follows and S > 1) a state index.
        k = 0
        while k < S and cur.peek(k) is not None and kind(cur.peek(k)) == "num":
            k += 1
        if k == 1 and S > 1 and _decimal(first) is not None:
            self.start = _one_hot(S, self._idx(cur.take("a state"), "states", allow_wild=False))
            return
        vec = cur.numbers(S, "'start:' vector", j0)
        if np.any(vec < 0) or np.any(vec > 1):
            raise cur.error("'start:' entries must lie in [0, 1]", j0)
        self.start = vec

    def _prob(self, what: str) -> float:
        j = self.cur.i
        p = self.cur.number(what)
        if not 0.0 <= p <= 1.0:
            raise self.cur.error(f"{what} {p!r} is not a probability in [0, 1]", j)
        return p

    def _probs(self, n: int, what: str, j: int) -> np.ndarray:
        vals = self.cur.numbers(n, what, j)
        bad = np.flatnonzero((vals < 0) | (vals > 1))
        if len(bad):
            raise self.cur.error(f"{what}: entry {vals[bad[0]]!r} is not a probability in [0, 1]", j)
        return vals

    def _table_line(self, j0: int, table: EntryTable, row_kind: str, col_kind: str) -> None:
        """The three forms of ``T:`` (rows (a, s), columns s') and ``O:`` (rows (a, s'), columns o)."""
        cur, key = self.cur, self.cur.texts[j0]
        line = cur.nums[j0]
        a = self._idx(cur.take("an action"), "actions")
        S, C = table.num_rows_s, table.num_cols
        if cur.peek() == ":":
            cur.i += 1
            s = self._idx(cur.take(f"a {row_kind[:-1]}"), row_kind)
            if cur.peek() == ":":  # entry form
                cur.i += 1
                c = self._idx(cur.take(f"a {col_kind[:-1]}"), col_kind)
                self._entries(table, a, s, c, self._prob(f"{key} probability"), line, j0)
                return
            # row form
            word = cur.peek()
            if word in ("uniform", "reset"):
                wj = cur.take(word)
                if word == "reset":
                    if key != "T":
                        raise cur.error("'reset' is only defined for T rows", wj)
                    row = self.start if self.start is not None else np.full(S, 1.0 / S)
                else:
                    row = np.full(C, 1.0 / C)
            else:
                row = self._probs(C, f"{key} row", j0)
            self._row(table, a, s, row, line, j0)
            return
        # matrix form: (S, C) for every row s of action a.  identity and uniform are generated
        # as entries, never as a dense (S, C) array (np.eye(10^5) is 74.5 GiB).
        word = cur.peek()
        if word in ("uniform", "identity"):
            wj = cur.take(word)
            if word == "identity":
                if C != S:
                    raise cur.error(f"'identity' needs a square matrix, but {key} is {S} x {C}", wj)
                self._charge(S * self._num_a(table, a), j0)
                diag = np.arange(S)
                self._block(table, a, WILD, diag, diag, np.ones(S), line)
            else:
                self._charge(S * C * self._num_a(table, a), j0)
                self._block(
                    table, a, WILD, np.repeat(np.arange(S), C), np.tile(np.arange(C), S), np.full(S * C, 1.0 / C), line
                )
            return
        mat = self._probs(S * C, f"{key} matrix", j0).reshape(S, C)  # spelled out in the file
        r_idx, c_idx = np.nonzero(mat)
        self._charge(len(r_idx) * self._num_a(table, a), j0)
        self._block(table, a, WILD, r_idx, c_idx, mat[r_idx, c_idx], line)

    @staticmethod
    def _num_a(table: EntryTable, a: int) -> int:
        """How many actions ``a`` covers (all of them for ``*``)."""
        return table.num_rows_a if a == WILD else 1

    def _entries(self, table: EntryTable, a: int, s: int, c: int, p: float, line: int, j0: int) -> None:
        """One ``key: a : s : c p`` line; a ``*`` column sets every column of the row(s)."""
        if c == WILD:
            table.wipes.append((self.seq, a, s))
            if p == 0.0:
                return  # a zero wipe is the whole effect (``T: * : * : * 0.0`` is common)
            self._row(table, a, s, np.full(table.num_cols, p), line, j0, wipe=False)
            return
        if a != WILD and s != WILD:
            table.a.append(a)
            table.s.append(s)
            table.c.append(c)
            table.v.append(p)
            table.seq.append(self.seq)
            table.line.append(line)
            return
        aa = np.arange(table.num_rows_a) if a == WILD else np.array([a])
        ss = np.arange(table.num_rows_s) if s == WILD else np.array([s])
        n = len(aa) * len(ss)
        self._charge(n, j0)
        table.chunks.append(
            (np.repeat(aa, len(ss)), np.tile(ss, len(aa)), np.full(n, c), np.full(n, p), self.seq, line)
        )

    def _row(self, table: EntryTable, a: int, s: int, row: np.ndarray, line: int, j0: int, wipe: bool = True) -> None:
        """Set row(s) ``(a, s)`` (``*`` for all) to ``row`` (C,); ``wipe`` first zeroes them."""
        if wipe:
            table.wipes.append((self.seq, a, s))
        nz = np.flatnonzero(row)
        if s != WILD:  # the common case, one row: no repeat/tile
            self._charge(len(nz) * self._num_a(table, a), j0)
            self._block(table, a, None, np.full(len(nz), s), nz, row[nz], line)
            return
        S = table.num_rows_s
        self._charge(len(nz) * S * self._num_a(table, a), j0)
        self._block(table, a, None, np.repeat(np.arange(S), len(nz)), np.tile(nz, S), np.tile(row[nz], S), line)

    def _block(
        self, table: EntryTable, a: int, wipe_s, rows_s: np.ndarray, cols: np.ndarray, vals: np.ndarray, line: int
    ) -> None:
        """Add entries ``(rows_s, cols, vals)`` (each (k,)) of one action, repeated over every
        action ``a`` covers; ``wipe_s`` (a row or ``WILD``) first zeroes those rows, None: no wipe.

        The caller has charged the entries (:meth:`_charge`) before building ``rows_s`` etc.
        """
        if wipe_s is not None:
            table.wipes.append((self.seq, a, wipe_s))
        k = len(vals)
        if a != WILD:
            table.chunks.append((np.full(k, a), rows_s, cols, vals, self.seq, line))
            return
        A = table.num_rows_a
        table.chunks.append(
            (np.repeat(np.arange(A), k), np.tile(rows_s, A), np.tile(cols, A), np.tile(vals, A), self.seq, line)
        )

    def _R(self, j0: int) -> None:
        cur = self.cur
        line = cur.nums[j0]
        a = self._idx(cur.take("an action"), "actions")
        cur.expect_colon("the R action")
        s = self._idx(cur.take("a start state"), "states")
        S, Z = len(self.sets["states"]), len(self.sets["observations"])
        if cur.peek() != ":":  # matrix form: (S', O) values
            mat = cur.numbers(S * Z, "R matrix", j0).reshape(S, Z)
            for s2 in range(S):
                for o in range(Z):
                    self.R.add(a, s, s2, o, float(mat[s2, o]), self.seq, line)
            return
        cur.i += 1
        s2 = self._idx(cur.take("an end state"), "states")
        if cur.peek() != ":":  # row form: one value per observation
            row = cur.numbers(Z, "R row", j0)
            for o in range(Z):
                self.R.add(a, s, s2, o, float(row[o]), self.seq, line)
            return
        cur.i += 1
        o = self._idx(cur.take("an observation"), "observations")
        self.R.add(a, s, s2, o, cur.number("the reward"), self.seq, line)


def parse_pomdp_text(text: str, source: str = "", max_bytes: int = MAX_BYTES) -> ParsedPOMDP:
    """Parse ``.pomdp`` text into raw assignments (see the module docstring for the forms).

    Args:
        text: the file contents (a leading UTF-8 byte-order mark is dropped).
        source: a label for messages.
        max_bytes: the limit of the estimated peak memory (hybridsa/io/cassandra_limits.py).

    Raises:
        CassandraFormatError: naming the line of the first malformed statement, or of the
            declaration or line that would take more than ``max_bytes``.
    """
    text = text.removeprefix(BOM)
    return _Parser(text, source, max_bytes).parse()
