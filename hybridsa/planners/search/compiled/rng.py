"""The kernel's random stream: SplitMix64 with its state in a planner-owned array.

numba's own ``np.random.random()`` reaches a thread-local Mersenne Twister through a C helper on
every draw: 33 ns per draw on a quiet core here and ~95 ns under load, against ~8 ns for this
inline generator (benchmarks measured side by side), and a Tiger simulation draws ~20 times.
SplitMix64 (Steele, Lea & Flood 2014; the seeder of xoshiro) passes BigCrush; a draw is the
top 53 bits of the mixed state, uniform on [0, 1).  ``normal`` turns two uniforms into one
standard normal (Box-Muller), for the cont-MOMDP's drift (hybridsa/planners/search/compiled/hidden.py).

The state is a (1,) uint64 array that the planner seeds from its numpy stream at every plan
call, so the stream is explicit, per planner, and the same in every process.
"""

from __future__ import annotations

import numpy as np
from numba import njit

_GOLDEN = np.uint64(0x9E3779B97F4A7C15)
_M1 = np.uint64(0xBF58476D1CE4E5B9)
_M2 = np.uint64(0x94D049BB133111EB)
_S30, _S27, _S31, _S11 = np.uint64(30), np.uint64(27), np.uint64(31), np.uint64(11)
_TO_UNIT = 1.0 / 9007199254740992.0  # 2**-53


def new_state(seed: int) -> np.ndarray:
    """A (1,) uint64 state array from an integer seed."""
    return np.array([seed & (2**64 - 1)], dtype=np.uint64)


@njit(cache=True, inline="always")
def raw64(state):
    """The next 64 random bits (uint64); advances ``state`` (shape (1,), uint64)."""
    z = state[0] + _GOLDEN
    state[0] = z
    z = (z ^ (z >> _S30)) * _M1
    z = (z ^ (z >> _S27)) * _M2
    return z ^ (z >> _S31)


@njit(cache=True, inline="always")
def uniform(state):
    """One float uniform on [0, 1); advances ``state`` (shape (1,), uint64)."""
    return np.float64(raw64(state) >> _S11) * _TO_UNIT


_S32 = np.uint64(32)
_LOW32 = np.uint64(0xFFFFFFFF)
_TO_UNIT32 = 1.0 / 4294967296.0  # 2**-32


@njit(cache=True, inline="always")
def open_uniform_pair(state):
    """Two uniforms on (0, 1) from one 64-bit draw, 32 bits each (never 0: ``(k + 0.5) / 2**32``).

    For products of many uniforms (a Gamma variate, hybridsa/planners/search/compiled/root.py), where a 2**-32 grid is far
    finer than anything the product resolves and half the draws halve the cost.
    """
    z = raw64(state)
    return (np.float64(z >> _S32) + 0.5) * _TO_UNIT32, (np.float64(z & _LOW32) + 0.5) * _TO_UNIT32


_TWO_PI = 2.0 * np.pi


@njit(cache=True, inline="always")
def normal(state):
    """One standard normal draw (Box-Muller, the cosine branch); advances ``state`` by two uniforms.

    ``1 - u`` lies in (0, 1], so the logarithm is finite.  The sine branch is dropped: keeping it
    would need a second state slot, and a drifting θ of K = 2 needs one normal per step.
    """
    r = np.sqrt(-2.0 * np.log(1.0 - uniform(state)))
    return r * np.cos(_TWO_PI * uniform(state))
