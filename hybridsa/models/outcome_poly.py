"""θ-polynomials of lowered HP²-MDP rows, evaluated in the search kernel and at a particle belief's particles.

An outcome ``k`` of a lowered row (hybridsa/models/lowered.py) has the probability
``sum_t term_coef[t] * prod_f θ[fac_var[f]] ** fac_pow[f]`` over its terms
``t in [out_term_start[k], out_term_start[k + 1])`` and their factors
``f in [term_fac_start[t], term_fac_start[t + 1])``.  Rows that do not depend on θ never get
here: they keep cumulative probabilities.
"""

from __future__ import annotations

from numba import njit

#: |p| below this is taken as round-off of a zero probability (transition_likelihood)
ROUND_OFF = 1e-12


@njit(cache=True, inline="always")
def poly_at(out_term_start, term_coef, term_fac_start, fac_var, fac_pow, k, theta):
    """Outcome ``k``'s probability polynomial evaluated at ``theta`` (shape (D,))."""
    total = 0.0
    for t in range(out_term_start[k], out_term_start[k + 1]):
        c = term_coef[t]
        for f in range(term_fac_start[t], term_fac_start[t + 1]):
            p = fac_pow[f]
            v = theta[fac_var[f]]
            c *= v if p == 1 else v**p
        total += c
    return total


@njit(cache=True)
def transition_likelihood(
    row_start,
    row_const,
    out_s2,
    out_cum,
    out_term_start,
    term_coef,
    term_fac_start,
    fac_var,
    fac_pow,
    r,
    s2,
    thetas,
    out,
):
    """``P(s2 | row r, θ_m)`` for every particle: ``out[m]`` = the sum over row ``r``'s outcomes into ``s2``.

    Args:
        r: the lowered row ``(s * X + x) * A + a``; thetas: (M, D) float64; out: (M,) float64, written.
        A constant row's outcome probability is its cumulative step (the same for every particle).
    """
    for m in range(thetas.shape[0]):
        out[m] = 0.0
    lo = row_start[r]
    for k in range(lo, row_start[r + 1]):
        if out_s2[k] != s2:
            continue
        if row_const[r]:
            p = out_cum[k] - (out_cum[k - 1] if k > lo else 0.0)
            for m in range(thetas.shape[0]):
                out[m] += p
            continue
        for m in range(thetas.shape[0]):
            out[m] += poly_at(out_term_start, term_coef, term_fac_start, fac_var, fac_pow, k, thetas[m])
    # The monomial form rounds a zero probability to about -1e-17 where the Bernstein form keeps it >= 0: clip
    # round-off only, so that a genuinely negative polynomial still reaches the caller's check.
    for m in range(thetas.shape[0]):
        if -ROUND_OFF < out[m] < 0.0:
            out[m] = 0.0
