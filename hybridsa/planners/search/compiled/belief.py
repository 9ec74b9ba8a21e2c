"""Categorical node beliefs in the kernel: the Bayes update from the lowered rows.

For a model lowered with a categorical hidden index (TabularPOMDP, CompiledSOSAS: Tiger, UAV,
the skill game) the outcomes of row ``(s, x, a)`` are the joint results ``(s', x', o)`` with
probability ``P(s', x', o | s, x, a)``, so the update of ``CategoricalBelief`` (hybridsa/beliefs/
categorical.py), ``b'(x') ∝ Σ_x b(x) L[x, x']`` with ``L[x, x'] = P(s', x', o | s, x, a)``, is a
scan of the X rows ``(s, ·, a)`` for the outcomes that match ``(s', o)``.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from hybridsa.planners.search.compiled.rows import hidden_after, row_of


def outcome_probs(lowered) -> np.ndarray:
    """The probability of every lowered outcome, shape (K,) float64 (constant rows only).

    The lowered model stores cumulative probabilities; their differences are the probabilities the
    model lowered (``TabularPOMDP.lower`` builds them as these differences).

    Raises:
        ValueError: a row whose probabilities depend on θ (no categorical update applies).
    """
    if not np.all(lowered.row_const):
        raise ValueError("categorical node beliefs need constant lowered rows; this model's rows depend on θ")
    p = np.zeros(len(lowered.out_cum))
    rs = lowered.row_start
    for r in np.flatnonzero(rs[1:] > rs[:-1]):
        lo, hi = rs[r], rs[r + 1]
        p[lo:hi] = np.diff(lowered.out_cum[lo:hi], prepend=0.0)
    return p


@njit(cache=True, inline="always")
def row_arrays(row_start, row_base, row_bit, out_s2, out_x2, out_x_and, out_o):
    """The arrays :func:`categorical_update` reads, as one tuple (a call per expanded node, not per step)."""
    return row_start, row_base, row_bit, out_s2, out_x2, out_x_and, out_o


@njit(cache=True)
def categorical_update(X, A, rows, out_p, b, s, a, s2, o, post):
    """Write the posterior of ``b (X,)`` after ``(s, a) -> (s2, o)`` into ``post (X,)``.

    ``rows`` is :func:`row_arrays` of the lowered model: rows per (s, x, a) or bit rows (rows.py).

    Returns:
        False when the observation has probability 0 under ``b`` (then ``post`` is a copy of ``b``,
        as the Python engine keeps the parent's belief on ImpossibleObservation), else True.
    """
    for x in range(X):
        post[x] = 0.0
    row_start, row_base, row_bit, out_s2, out_x2, out_x_and, out_o = rows
    for x in range(X):
        bx = b[x]
        if bx == 0.0:
            continue
        r = row_of(row_base, row_bit, X, A, s, x, a)
        for k in range(row_start[r], row_start[r + 1]):
            if out_s2[k] == s2 and out_o[k] == o:
                post[hidden_after(out_x_and, out_x2, x, k)] += bx * out_p[k]
    z = 0.0
    for x in range(X):
        z += post[x]
    if not z > 0.0:
        for x in range(X):
            post[x] = b[x]
        return False
    for x in range(X):
        post[x] /= z
    return True
