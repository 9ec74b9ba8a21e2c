"""A memo of network outputs keyed by ``(s, togo, belief)``, in the kernel.

Exact categorical beliefs recur: on Tiger every history with the same difference of left and
right hearings has the same belief, so most new nodes ask the network about an input it has
seen (the Python Guide memoises them for this reason).  The table is open addressing with linear
probing over ``M`` slots (a power of two), filled to at most half, then only read (as the
Python memo stops growing at its ``cache_size``).  A hit needs ``s``, ``togo`` and every belief
entry bitwise equal, so a hit returns exactly what the forward pass would: the memo changes
speed, never results.

Arrays: ``keys (M, 2 + X)`` float64 rows ``[s, togo, b...]``; ``outs (M, 1 + A)`` the stored
:func:`~hybridsa.planners.search.compiled.net.net_forward` outputs; ``used (M,)`` bool; ``fill (1,)``
int64 slots in use.
"""

from __future__ import annotations

import numpy as np
from numba import njit

_P1 = np.uint64(0x9E3779B97F4A7C15)
_P2 = np.uint64(0xC2B2AE3D27D4EB4F)
_P3 = np.uint64(0x100000001B3)
_SCALE = 4503599627370496.0  # 2**52: a probability in [0, 1] to an integer, for the hash only


def new_memo(slots: int, num_hidden: int, num_actions: int) -> tuple:
    """Empty memo arrays ``(keys, outs, used, fill)`` with ``slots`` (a power of two) entries; one slot
    is a memo that never stores (every evaluation runs the network)."""
    if slots < 1 or slots & (slots - 1):
        raise ValueError(f"memo slots must be a power of two >= 1, got {slots}")
    return (
        np.zeros((slots, 2 + num_hidden)),
        np.zeros((slots, 1 + num_actions)),
        np.zeros(slots, dtype=np.bool_),
        np.zeros(1, dtype=np.int64),
    )


@njit(cache=True)
def memo_find(keys, used, s, togo, b):
    """``(slot, hit)``: the slot holding ``(s, togo, b (X,))``, or the empty slot where it would go
    (``hit`` False); slot -1 when the table holds no such entry and has no empty slot on the probe."""
    M = used.shape[0]
    X = b.shape[0]
    h = np.uint64(s) * _P1 ^ np.uint64(togo) * _P2
    for i in range(X):
        h = (h ^ np.uint64(b[i] * _SCALE)) * _P3
    j = np.int64(h & np.uint64(M - 1))
    for _ in range(M):
        if not used[j]:
            return j, False
        if keys[j, 0] == s and keys[j, 1] == togo:
            same = True
            for i in range(X):
                if keys[j, 2 + i] != b[i]:
                    same = False
                    break
            if same:
                return j, True
        j = (j + 1) & (M - 1)
    return np.int64(-1), False


@njit(cache=True)
def memo_store(keys, outs, used, fill, slot, s, togo, b, out):
    """Store ``out`` for ``(s, togo, b)`` at the empty ``slot`` from :func:`memo_find`, while the
    table is at most half full (longer probes would cost more than they save)."""
    if slot < 0 or 2 * (fill[0] + 1) > used.shape[0]:
        return
    keys[slot, 0] = s
    keys[slot, 1] = togo
    for i in range(b.shape[0]):
        keys[slot, 2 + i] = b[i]
    for i in range(out.shape[0]):
        outs[slot, i] = out[i]
    used[slot] = True
    fill[0] += 1


@njit(cache=True)
def _rehash(keys, outs, used, new_keys, new_outs, new_used, new_fill):
    for j in range(used.shape[0]):
        if used[j]:
            s, togo = np.int64(keys[j, 0]), np.int64(keys[j, 1])
            slot, _ = memo_find(new_keys, new_used, s, togo, keys[j, 2:])
            memo_store(new_keys, new_outs, new_used, new_fill, slot, s, togo, keys[j, 2:], outs[j])


def grown(memo: tuple, max_slots: int) -> tuple:
    """``memo`` with twice the slots (entries re-inserted) once it is half full, while under
    ``max_slots``; else ``memo`` itself.  The planner calls it between kernel calls, so the table
    costs memory (and first-touch page faults) in proportion to the distinct inputs seen."""
    keys, outs, used, fill = memo
    M = used.shape[0]
    if M < 2 or 2 * (fill[0] + 1) <= M or 2 * M > max_slots:
        return memo
    new = new_memo(2 * M, keys.shape[1] - 2, outs.shape[1] - 1)
    _rehash(keys, outs, used, *new)
    return new
