"""A belief over θ as a mixture table: what the compiled search draws one root sample from per simulation.

Both θ-beliefs of BAMCP are mixtures:

* the exact polynomial belief (:class:`~hybridsa.beliefs.polynomial.PolynomialBelief`) with non-negative Bernstein
  coefficients is, per group of parameters, a mixture of Beta products (box) or of Dirichlets (simplex) with weights
  ``c * basis_integral`` (:mod:`hybridsa.beliefs.bernstein_sampling`);
* a particle belief (:class:`~hybridsa.beliefs.particles.ParticleBelief`) is a mixture of point masses;
* a categorical belief over a hidden index (:class:`~hybridsa.beliefs.categorical.CategoricalBelief`, the sparse one)
  is one over the indices themselves: the draw is the hidden index ``x`` of the simulation, and θ is empty.

A :class:`MixtureTable` holds either as flat arrays; the search kernel draws from it with
:func:`hybridsa.planners.search.compiled.root.draw_root` (pick a component of each group by its cumulative weight, then draw
it), so root samples cost a fraction of a simulation and no sample array crosses from Python.  Why a table and not
``belief.sample(rng, n)`` (the Python path, kept as the reference): a draw from 500 particles cost 0.65 µs and one from
a degree-12 polynomial 4.4 µs on the Python side, 10-50 % of a decision at 0.05 s (issue measurements, docs/ch5.md).

Components of kind BETA, for group ``g`` and component ``c``: axis ``j`` of the group is parameter ``var[g, j]``, drawn
from ``Beta(comp[c, j] + 1, deg[g, j] - comp[c, j] + 1)``.  Kind DIRICHLET (one group, the simplex): component ``c`` is
``Dirichlet(comp[c, :] + 1)`` over parameters ``var[0, :]``.  Kind POINTS (one group): component ``c`` is the point
``points[c]``.  Kind CATEGORICAL (one group): component ``c`` is the hidden index ``comp[c, 0]``.
"""

from __future__ import annotations

import functools
from typing import NamedTuple

import numpy as np

POINTS, BETA, DIRICHLET, CATEGORICAL = 0, 1, 2, 3


class MixtureTable(NamedTuple):
    """A θ-belief as mixture components (module docstring); G groups, C components in all, W axes per group at most.

    Attributes:
        kind: POINTS, BETA, DIRICHLET or CATEGORICAL.
        cum: (C,) float64, the cumulative weights within each group's segment (the segment's last entry is its
            total; weights need not be normalised).
        seg: (G + 1,) int64, group ``g``'s components are ``seg[g] .. seg[g + 1] - 1``.
        var: (G, W) int64, the parameter index of each axis of a group (-1 padding).
        width: (G,) int64, a group's axes (box) or components (simplex).
        deg: (G, W) int64, the Bernstein degree of each box axis; simplex: ``deg[0, 0]`` is the total degree.
        comp: (C, W) int64, a component's multi-index (box: per axis; simplex: all N entries; categorical: the
            hidden index in column 0).
        points: (M, D) float64, the particles (kind POINTS; (0, D) otherwise).
    """

    kind: int
    cum: np.ndarray
    seg: np.ndarray
    var: np.ndarray
    width: np.ndarray
    deg: np.ndarray
    comp: np.ndarray
    points: np.ndarray


def _empty_int(rows: int, cols: int) -> np.ndarray:
    return np.zeros((rows, cols), dtype=np.int64)


def particle_table(thetas: np.ndarray, weights: np.ndarray) -> MixtureTable:
    """The table of a weighted particle set: ``thetas`` (M, D), ``weights`` (M,) summing to 1."""
    cum = np.cumsum(weights)
    return MixtureTable(
        POINTS,
        cum,
        np.array([0, len(cum)], dtype=np.int64),
        _empty_int(1, 1),
        np.zeros(1, dtype=np.int64),
        _empty_int(1, 1),
        _empty_int(len(cum), 1),
        np.ascontiguousarray(thetas, dtype=np.float64),
    )


@functools.lru_cache(maxsize=64)
def _one_group(size: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``(seg, var, width, deg, points)`` of a one-group table of ``size`` components without axes (shared and
    read-only: a categorical table is made at every decision, and these are most of its arrays)."""
    out = (np.array([0, size], dtype=np.int64), _empty_int(1, 1), np.zeros(1, dtype=np.int64), _empty_int(1, 1))
    out += (np.zeros((0, 0)),)
    for a in out:
        a.setflags(write=False)
    return out


@functools.lru_cache(maxsize=64)
def _all_indices(size: int) -> np.ndarray:
    """``comp`` of a dense categorical table: the indices 0 .. size - 1 as a column (read-only)."""
    out = np.arange(size, dtype=np.int64).reshape(size, 1)
    out.setflags(write=False)
    return out


def categorical_table(probs: np.ndarray, support: np.ndarray | None = None) -> MixtureTable:
    """The table of a categorical belief: ``probs`` (C,) over the hidden indices ``support`` (C,) (None: 0 .. C-1)."""
    seg, var, width, deg, points = _one_group(len(probs))
    comp = _all_indices(len(probs)) if support is None else np.ascontiguousarray(support, dtype=np.int64)[:, None]
    return MixtureTable(CATEGORICAL, probs.cumsum(), seg, var, width, deg, comp, points)  # the method: 2 µs faster


def polynomial_table(factors, domain: str, dim: int) -> MixtureTable | None:
    """The table of a polynomial belief's ``factors`` ``((vars, BernsteinPoly), ...)`` over ``dim`` parameters.

    Returns:
        None when a group has a negative coefficient (then it is not a mixture; the belief's own sampler, which
        elevates the degree or runs MCMC, draws the root samples).
    """
    if any(p.min_coeff() < 0.0 for _, p in factors):
        return None
    G = len(factors)
    W = max(len(g) for g, _ in factors) if domain == "box" else dim
    var, deg = np.full((G, W), -1, dtype=np.int64), _empty_int(G, W)
    width = np.zeros(G, dtype=np.int64)
    cums, comps, seg = [], [], [0]
    for gi, (g, p) in enumerate(factors):
        if domain == "box":
            idx = np.indices(p.coeffs.shape).reshape(len(g), -1).T  # C-order, as coeffs.ravel()
            w = p.coeffs.ravel()
            var[gi, : len(g)] = g
            deg[gi, : len(g)] = p.degree
            width[gi] = len(g)
        else:
            mask = p.valid_mask()
            part = np.argwhere(mask)
            idx = np.concatenate([part, p.degree - part.sum(1, keepdims=True)], axis=1)
            w = p.coeffs[mask]
            var[gi] = np.arange(dim)
            deg[gi, 0] = p.degree
            width[gi] = dim
        full = np.zeros((len(w), W), dtype=np.int64)
        full[:, : idx.shape[1]] = idx
        cums.append(np.cumsum(w))
        comps.append(full)
        seg.append(seg[-1] + len(w))
    return MixtureTable(
        BETA if domain == "box" else DIRICHLET,
        np.concatenate(cums),
        np.array(seg, dtype=np.int64),
        var,
        width,
        deg,
        np.concatenate(comps),
        np.zeros((0, dim)),
    )
