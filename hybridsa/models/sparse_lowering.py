"""A :class:`~hybridsa.models.sparse_pomdp.SparsePOMDP` lowered to the compiled search's arrays, with numpy.

The lowering is the one :meth:`TabularPOMDP.lower <hybridsa.models.pomdp.TabularPOMDP.lower>` gives a dense
file model (hidden kind "categorical", one observable state ``s = 0``), built from the CSR tables without a
Python loop per row: a row ``(0, x, a)`` (flat index ``x * A + a``, the row of ``T``) lists the joint
outcomes ``(s' = 0, x', o)`` with probability ``T[x, a, x'] * O[a, x', o]``, reward ``R[x, a]`` and
``done = terminal_hidden[x']``, in the order :meth:`SparsePOMDP.step` builds them (``x'`` ascending, then ``o``
ascending).  The cumulative probabilities are summed left to right within each row, as ``step`` sums them, and the
last is pinned to 1, so both engines map the same uniform draw to the same outcome.

Sizes: ``K = sum over T entries (x, a, x') of nnz(O row a * X + x')`` outcomes, ~65 bytes each (int64 s', x',
o and two term starts, float64 reward, cumulative and probability, bool done).  A TagAvoid-sized file (870 states, 5
actions, 30 observations, a few entries per row) has ~4 * 10^4 outcomes and lowers in a few milliseconds.
"""

from __future__ import annotations

import numpy as np

from hybridsa.models.lowered import LoweredModel
from hybridsa.types import ModelError

#: The largest |row sum - 1| of a lowered row (build_lowered's bound): T and O rows are each normalised, so their
#: products sum to 1 within rounding.
ROW_SUM_TOL = 1e-9


def _row_cumsum(prob: np.ndarray, row_start: np.ndarray) -> np.ndarray:
    """Cumulative sums of ``prob`` (K,) restarted at every row of ``row_start`` (R + 1,), last of each row = 1.

    Summed left to right within a row (the order ``SparsePOMDP.step`` and ``build_lowered`` add them in), one
    vectorised pass per column position: a global cumsum minus row offsets would differ from theirs in the last
    bits and could send a uniform draw at a boundary to the neighbouring outcome.
    """
    counts = np.diff(row_start)
    cum = prob.copy()
    # rows by length, longest first: the rows that have a k-th outcome are a prefix, so the passes cost K in all
    order = np.argsort(-counts, kind="stable")
    starts, lengths = row_start[:-1][order], counts[order]
    for k in range(1, int(lengths[0]) if len(lengths) else 0):
        live = starts[: int(np.searchsorted(-lengths, -k, side="left"))] + k
        cum[live] += cum[live - 1]
    last = row_start[1:][counts > 0] - 1
    bad = np.flatnonzero(np.abs(cum[last] - 1.0) > ROW_SUM_TOL)
    if len(bad):
        r = int(np.flatnonzero(counts > 0)[bad[0]])
        raise ModelError(f"row {r} of the lowered model sums to {float(cum[last[bad[0]]])!r}, not 1")
    cum[last] = 1.0
    return cum


def lower_sparse(model) -> LoweredModel:
    """``model`` (a SparsePOMDP) as a :class:`~hybridsa.models.lowered.LoweredModel` (family "tabular").

    Args:
        model: a :class:`~hybridsa.models.sparse_pomdp.SparsePOMDP`: ``T`` CSR (X * A, X), ``O`` CSR (A * X, Z),
            ``R`` (X, A), ``terminal_hidden`` (X,).

    Returns:
        the lowered model: S = 1, X hidden indices, A actions, Z observations, X * A constant rows (row
        ``x * A + a``), every action legal, no terminal observable state (an episode ends on entering a terminal
        hidden state: the outcome's ``done``).

    Raises:
        ModelError: a row whose joint probabilities do not sum to 1 within :data:`ROW_SUM_TOL`.
    """
    X, A, Z = model.num_hidden, model.num_actions, model.num_observations
    T, O = model.T, model.O
    # T's entries (x, a) -> x' in row order (x' ascending within a row: the CSR is sorted)
    t_row = np.repeat(np.arange(X * A, dtype=np.int64), np.diff(T.indptr))
    t_x2 = T.indices.astype(np.int64)
    o_row = (t_row % A) * X + t_x2  # each entry's observation row: a * X + x'
    per_entry = np.diff(O.indptr)[o_row]  # outcomes (x', o) each T entry expands to
    K = int(per_entry.sum())
    entry = np.repeat(np.arange(len(t_row)), per_entry)  # the T entry of each outcome
    first = np.cumsum(per_entry) - per_entry  # each entry's first outcome
    o_pos = O.indptr[o_row][entry] + (np.arange(K) - first[entry])  # its O entry
    row_start = np.zeros(X * A + 1, dtype=np.int64)
    np.cumsum(np.bincount(t_row[entry], minlength=X * A), out=row_start[1:])
    prob = T.data[entry] * O.data[o_pos]
    x2 = t_x2[entry]
    rows = t_row[entry]
    return LoweredModel(
        "tabular",
        "categorical",
        1,
        X,
        A,
        Z,
        0,
        model.discount,
        np.arange(A, dtype=np.int64)[None, :],
        np.array([A], dtype=np.int64),
        np.zeros(1, dtype=bool),
        row_start,
        np.ones(X * A, dtype=bool),
        np.zeros(K, dtype=np.int64),
        x2,
        O.indices[o_pos].astype(np.int64),
        model.R.reshape(-1)[rows].astype(np.float64),  # R[x, a] at flat index x * A + a: the row's own index
        model.terminal_hidden[x2].copy(),
        _row_cumsum(prob, row_start),
        np.arange(K + 1, dtype=np.int64),  # one constant term per outcome, as build_lowered lays them out
        prob,
        np.zeros(K + 1, dtype=np.int64),
        np.zeros(0, dtype=np.int64),
        np.zeros(0, dtype=np.int64),
    )
