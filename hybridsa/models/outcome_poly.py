"""θ-polynomials of lowered HP²-MDP rows, evaluated in the kernel.

An outcome ``k`` of a lowered row (hybridsa/models/lowered.py) has the probability
``sum_t term_coef[t] * prod_f θ[fac_var[f]] ** fac_pow[f]`` over its terms
``t in [out_term_start[k], out_term_start[k + 1])`` and their factors
``f in [term_fac_start[t], term_fac_start[t + 1])``.  Rows that do not depend on θ never get
here: they keep cumulative probabilities.
"""

from __future__ import annotations

from numba import njit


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
