"""The row of a step and the hidden index after it, for both row layouts of a lowered model
(hybridsa/models/lowered.py): rows per ``(s, x, a)``, or *bit rows* per ``(s, a)`` and the one bit of ``x`` they read.

Helpers over arrays (not the ModelArrays tuple: a tuple handed to a helper at every step measured 2-5x slower in the
kernel's loop), inlined.  Rows per ``(s, x, a)`` come with ``row_base = row_bit = out_x_and = None``
(``LoweredModel.arrays``), and the layout is chosen by type (``numba.extending.overload``), so numba compiles the
kernel for each layout with only its own code: the models that do not use bit rows pay nothing for them.
"""

from __future__ import annotations

from numba import types
from numba.extending import overload


def row_of(row_base, row_bit, X, A, s, x, a):
    """The row index of hidden index ``x`` taking action ``a`` in observable state ``s``."""
    if row_base is None:
        return (s * X + x) * A + a
    j = s * A + a
    b = row_bit[j]
    return row_base[j] if b < 0 else row_base[j] + ((x >> b) & 1)


def hidden_after(out_x_and, out_x2, x, k):
    """The hidden index after outcome ``k`` of a row that ``x`` took: ``out_x2[k]``, or with bit rows the hidden
    index with its bits masked and set, ``(x & out_x_and[k]) | out_x2[k]``."""
    return out_x2[k] if out_x_and is None else (x & out_x_and[k]) | out_x2[k]


@overload(row_of, inline="always")
def _row_of(row_base, row_bit, X, A, s, x, a):
    if isinstance(row_base, types.NoneType):

        def dense(row_base, row_bit, X, A, s, x, a):
            return (s * X + x) * A + a

        return dense

    def bits(row_base, row_bit, X, A, s, x, a):
        j = s * A + a
        b = row_bit[j]
        if b < 0:
            return row_base[j]
        return row_base[j] + ((x >> b) & 1)

    return bits


@overload(hidden_after, inline="always")
def _hidden_after(out_x_and, out_x2, x, k):
    if isinstance(out_x_and, types.NoneType):

        def dense(out_x_and, out_x2, x, k):
            return out_x2[k]

        return dense

    def bits(out_x_and, out_x2, x, k):
        return (x & out_x_and[k]) | out_x2[k]

    return bits
