"""The row of a step and the hidden index after it, for both row layouts of a lowered model
(hybridsa/models/lowered.py): rows per ``(s, x, a)``, or *bit rows* per ``(s, a)`` and the one bit of ``x`` they read.

Inline helpers over arrays (not the ModelArrays tuple: a tuple handed to a helper at every step measured 2-5x
slower in the kernel's loop).  The layout test is one length check that every step of a simulation repeats with
the same answer, so the branch is free after the first step.
"""

from __future__ import annotations

from numba import njit


@njit(cache=True, inline="always")
def row_of(row_base, row_bit, X, A, s, x, a):
    """The row index of hidden index ``x`` taking action ``a`` in observable state ``s``."""
    if row_base.shape[0] == 0:
        return (s * X + x) * A + a
    j = s * A + a
    b = row_bit[j]
    if b < 0:
        return row_base[j]
    return row_base[j] + ((x >> b) & 1)


@njit(cache=True, inline="always")
def hidden_after(out_x_and, out_x2, x, k):
    """The hidden index after outcome ``k`` of a row that ``x`` took: ``out_x2[k]``, or with bit rows the hidden
    index with its bits masked and set, ``(x & out_x_and[k]) | out_x2[k]``."""
    if out_x_and.shape[0] == 0:
        return out_x2[k]
    return (x & out_x_and[k]) | out_x2[k]
