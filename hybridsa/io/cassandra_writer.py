"""Write a hybridsa POMDP as a Cassandra ``.pomdp`` file that :func:`read_pomdp` reads back exactly.

Only the entry forms are written (one non-zero per line), with ``repr`` floats, which round-trip
a double exactly; names are kept when they are legal identifiers of the format, else indices.
Rewards are written as ``R: a : s : * : * r`` (the model's R is already an expectation).

The writer refuses what the reader would refuse (:func:`check_writable`: shapes, non-finite
numbers, entries outside [0, 1], rows or a start vector that do not sum to 1 within the
reader's tolerance), before any text is built; :func:`write_pomdp` then writes the file whole
(a temporary file renamed over the target), so a failure never leaves half a file.
"""

from __future__ import annotations

import os
import re
from pathlib import Path

import numpy as np
import scipy.sparse as sp

from hybridsa.io.cassandra_parser import BODY_KEYS, HEADER_KEYS
from hybridsa.io.cassandra_resolve import DEFAULT_TOLERANCE
from hybridsa.types import ModelError

_NAME = re.compile(r"[A-Za-z][A-Za-z0-9_\-]*\Z")
_RESERVED = set(HEADER_KEYS + BODY_KEYS) | {"uniform", "identity", "reset", "include", "exclude", "reward", "cost"}


def _labels(names, n: int):
    """The names if all are legal, distinct and unreserved; else None (indices are written)."""
    if names is None or len(names) != n:
        return None
    names = [str(x) for x in names]
    if len(set(names)) != n or any(not _NAME.match(x) or x in _RESERVED for x in names):
        return None
    return names


def _sparse(model):
    from hybridsa.models.pomdp import TabularPOMDP
    from hybridsa.models.sparse_pomdp import SparsePOMDP

    if isinstance(model, SparsePOMDP):
        return model
    if isinstance(model, TabularPOMDP):
        if model.num_states != 1 or model.O is None:
            raise ValueError(
                "only a standard POMDP (one observable state, an O table) can be written "
                f"as a .pomdp file; this TabularPOMDP has {model.num_states} observable states"
            )
        return SparsePOMDP.from_dense(model)
    raise TypeError(f"cannot write a {type(model).__name__} as a .pomdp file")


def _check_table(M, shape: tuple, what: str, label) -> None:
    """A probability table the reader accepts: ``shape``, entries finite in [0, 1], rows summing to 1."""
    if M.shape != shape:
        raise ModelError(f"cannot write: {what} has shape {M.shape}, expected {shape}")
    M = sp.csr_matrix(M)
    d = M.data
    bad = np.flatnonzero(~np.isfinite(d) | (d < 0) | (d > 1))
    if len(bad):
        r = int(np.searchsorted(M.indptr, bad[0], side="right") - 1)
        raise ModelError(
            f"cannot write: {what} row {label(r)} has entry {float(d[bad[0]])!r} "
            f"(outcome {int(M.indices[bad[0]])}), not a probability in [0, 1]"
        )
    sums = np.asarray(M.sum(axis=1)).ravel()
    bad = np.flatnonzero(~(np.abs(sums - 1.0) <= DEFAULT_TOLERANCE))
    if len(bad):
        r = int(bad[0])
        raise ModelError(
            f"cannot write: {what} row {label(r)} sums to {float(sums[r])!r}, not 1 within the "
            f"reader's tolerance {DEFAULT_TOLERANCE:g} ({len(bad)} such row(s))"
        )


def check_writable(m, start=None) -> None:
    """Refuse a SparsePOMDP (and start vector) that :func:`~hybridsa.io.read_pomdp` would refuse.

    Args:
        m: a SparsePOMDP-like model: ``T`` (X*A, X), ``O`` (A*X, Z), ``R`` (X, A), ``discount``.
        start: optional (X,) start distribution.

    Raises:
        ModelError: naming the table, the row (state and action) and the value.
    """
    X, A, Z = m.num_hidden, m.num_actions, m.num_observations
    if not 0.0 <= m.discount <= 1.0:
        raise ModelError(f"cannot write: discount {m.discount!r} is not in [0, 1]")
    _check_table(m.T, (X * A, X), "T", lambda r: f"(state {r // A}, action {r % A})")
    _check_table(m.O, (A * X, Z), "O", lambda r: f"(action {r // X}, end state {r % X})")
    R = np.asarray(m.R, dtype=float)
    if R.shape != (X, A):
        raise ModelError(f"cannot write: R has shape {R.shape}, expected ({X}, {A})")
    bad = np.argwhere(~np.isfinite(R))
    if len(bad):
        x, a = (int(i) for i in bad[0])
        raise ModelError(f"cannot write: R(state {x}, action {a}) = {float(R[x, a])!r} is not finite")
    if start is not None:
        start = np.asarray(start, dtype=float)
        if start.shape != (X,):
            raise ValueError(f"start must have shape ({X},), got {start.shape}")
        bad = np.flatnonzero(~np.isfinite(start) | (start < 0) | (start > 1))
        if len(bad):
            raise ModelError(f"cannot write: start[{int(bad[0])}] = {float(start[bad[0]])!r} is not a probability")
        if not abs(start.sum() - 1.0) <= DEFAULT_TOLERANCE:
            raise ModelError(f"cannot write: the start distribution sums to {float(start.sum())!r}, not 1")


def format_pomdp(model, start=None, comment: str | None = None) -> str:
    """The ``.pomdp`` text of ``model``.

    Args:
        model: a SparsePOMDP or a TabularPOMDP with one observable state.
        start: shape (X,) initial distribution (default uniform).
        comment: optional first-line comment.

    Returns:
        the file text.

    Raises:
        ModelError: the model or ``start`` would not read back (see :func:`check_writable`).
    """
    m = _sparse(model)
    check_writable(m, start)
    X, A, Z = m.num_hidden, m.num_actions, m.num_observations
    names = getattr(m, "names", {}) or {}
    hs, acts, obs = (_labels(names.get(k), n) for k, n in (("hidden", X), ("actions", A), ("observations", Z)))
    h = hs if hs is not None else [str(i) for i in range(X)]
    ac = acts if acts is not None else [str(i) for i in range(A)]
    ob = obs if obs is not None else [str(i) for i in range(Z)]
    out = []
    if comment:
        out.extend(f"# {ln}" for ln in comment.splitlines())
    out.append(f"discount: {m.discount!r}")
    out.append("values: reward")
    out.append(f"states: {' '.join(hs) if hs else X}")
    out.append(f"actions: {' '.join(acts) if acts else A}")
    out.append(f"observations: {' '.join(obs) if obs else Z}")
    if start is None:
        out.append("start: uniform")
    else:
        start = np.asarray(start, dtype=float)  # shape and values checked by check_writable
        out.append("start: " + " ".join(repr(float(p)) for p in start))
    T = m.T.tocoo()
    x, a = np.divmod(T.row, A)
    order = np.lexsort((T.col, x, a))
    for i in order:
        out.append(f"T: {ac[a[i]]} : {h[x[i]]} : {h[T.col[i]]} {float(T.data[i])!r}")
    O = m.O.tocoo()
    oa, ox = np.divmod(O.row, X)
    for i in np.lexsort((O.col, ox, oa)):
        out.append(f"O: {ac[oa[i]]} : {h[ox[i]]} : {ob[O.col[i]]} {float(O.data[i])!r}")
    for xi, ai in zip(*np.nonzero(m.R)):
        out.append(f"R: {ac[ai]} : {h[xi]} : * : * {float(m.R[xi, ai])!r}")
    out.append("")
    return "\n".join(out)


def write_pomdp(path, model, start=None, comment: str | None = None) -> Path:
    """Write :func:`format_pomdp`'s text to ``path`` and return the path.

    The text is built (and the model checked) first, then written to a temporary file beside
    ``path`` and renamed over it: a refused model or a failed write leaves ``path`` untouched.
    """
    path = Path(path)
    text = format_pomdp(model, start, comment)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        tmp.write_text(text, encoding="utf-8")
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)
    return path
