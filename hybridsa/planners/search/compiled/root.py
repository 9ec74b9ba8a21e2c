"""Root samples drawn inside the search kernel, one per simulation, from a belief's mixture table.

A belief that lowers to a :class:`~hybridsa.beliefs.mixture_table.MixtureTable` (its ``lower_root`` method: the
polynomial belief, the particle beliefs and the categorical ones) hands the kernel its mixture; :func:`draw_root`
writes one θ into the simulation's buffer, or returns its hidden index.  Everything else (the BA-MOMDP's beliefs)
keeps root samples drawn in Python as arrays (``LoweredModel.sample_root``).

Beta and Dirichlet components have integer parameters (a Bernstein basis function is ``Beta(k + 1, n - k + 1)``), so
a Gamma(a) variate is ``-log`` of a product of ``a`` uniforms: one log per variate, no rejection loop, all from the
kernel's own stream (rng.py), two per 64-bit draw.  A degree-12 axis costs 7 draws and two logs.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from hybridsa.beliefs.mixture_table import BETA, CATEGORICAL, POINTS, MixtureTable
from hybridsa.planners.search.compiled.rng import open_uniform_pair, uniform

#: Below this the running product of uniforms is folded into the log sum (it would underflow past ~700 factors).
_FOLD = 1e-280


def lower_root(belief, lowered) -> MixtureTable | None:
    """The belief's mixture table for ``lowered``'s kernel, or None (root samples then come from Python).

    A model whose hidden part is θ alone (``hidden == "theta"``) takes a θ-table of ``lowered.theta_dim``
    parameters; one with a categorical hidden index takes a CATEGORICAL table over its indices.  The belief declares
    its table through ``lower_root()`` (None: it has none, e.g. signed polynomial coefficients).
    """
    if lowered.hidden not in ("theta", "categorical"):
        return None
    hook = getattr(belief, "lower_root", None)
    table = hook() if hook is not None else None
    if table is None:
        return None
    if lowered.hidden == "categorical":
        if table.kind != CATEGORICAL:
            return None
        if table.comp.shape[0] and int(table.comp[-1, 0]) >= lowered.num_hidden:
            raise ValueError(
                f"the belief's hidden indices must be ints in [0, {lowered.num_hidden}); it reaches "
                f"{int(table.comp[-1, 0])}"
            )
        return table
    if table.kind == CATEGORICAL:
        return None
    dim = table.points.shape[1] if table.kind == POINTS else int(table.var.max()) + 1
    if dim != lowered.theta_dim:
        raise ValueError(f"the belief's mixture has {dim} parameters; the lowered model has θ of {lowered.theta_dim}")
    return table


@njit(cache=True, inline="always")
def gamma_int(a, rng):
    """One ``Gamma(a, 1)`` variate for an integer ``a >= 1``: ``-log`` of a product of ``a`` uniforms on (0, 1),
    drawn two per 64-bit draw (rng.py, ``open_uniform_pair``)."""
    prod, acc = 1.0, 0.0
    for _ in range(a >> 1):
        u, v = open_uniform_pair(rng)
        prod *= u * v
        if prod < _FOLD:
            acc -= math.log(prod)
            prod = 1.0
    if a & 1:
        prod *= open_uniform_pair(rng)[0]
    return acc - math.log(prod)


@njit(cache=True)
def draw_root(kind, cum, seg, var, width, deg, comp, points, theta, rng):
    """One draw of the mixture (the fields of a MixtureTable): θ is written into ``theta`` (D,), and the hidden index
    is returned (the drawn index for a CATEGORICAL table, else 0); advances ``rng``."""
    x = 0
    for g in range(seg.shape[0] - 1):
        lo, hi = seg[g], seg[g + 1] - 1
        u = uniform(rng) * cum[hi]
        while lo < hi:  # the first cumulative above u (bisect_right); the last component absorbs round-off
            mid = (lo + hi) >> 1
            if u < cum[mid]:
                hi = mid
            else:
                lo = mid + 1
        c = lo
        if kind == CATEGORICAL:
            x = comp[c, 0]
        elif kind == POINTS:
            for d in range(theta.shape[0]):
                theta[d] = points[c, d]
        elif kind == BETA:
            for j in range(width[g]):
                k = comp[c, j]
                ga = gamma_int(k + 1, rng)
                theta[var[g, j]] = ga / (ga + gamma_int(deg[g, j] - k + 1, rng))
        else:  # DIRICHLET
            tot = 0.0
            for j in range(width[g]):
                v = gamma_int(comp[c, j] + 1, rng)
                theta[var[g, j]] = v
                tot += v
            for j in range(width[g]):
                theta[var[g, j]] /= tot
    return x


@njit(cache=True)
def _draw_many(kind, cum, seg, var, width, deg, comp, points, out, xs, rng):
    for i in range(out.shape[0]):
        xs[i] = draw_root(kind, cum, seg, var, width, deg, comp, points, out[i], rng)


def draw_many(table: MixtureTable, n: int, dim: int, rng: np.ndarray) -> np.ndarray:
    """``n`` draws of ``table`` as the kernel makes them: θ (n, dim), or for a CATEGORICAL table (dim 0) the hidden
    indices (n,) (tests and benchmarks)."""
    out, xs = np.empty((n, dim)), np.empty(n, dtype=np.int64)
    _draw_many(*table, out, xs, rng)
    return xs if table.kind == CATEGORICAL else out
