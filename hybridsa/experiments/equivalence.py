"""Equivalence tests for paired results: two one-sided t-tests (TOST).

An interval that contains 0 says only that a difference was not detected; it does not show that
two planners are equal.  TOST (Schuirmann 1987) does: with a margin ``Δ > 0`` fixed in advance it
tests ``H0: |μ| ≥ Δ`` against ``H1: |μ| < Δ`` by two one-sided t-tests on the paired differences,

    p_lower = P(T ≥ (mean + Δ) / sem),   p_upper = P(T ≤ (mean − Δ) / sem),   T ~ t(n − 1),

and declares equivalence at level α when both p-values are below α, i.e. when the
(1 − 2α) t-interval of the mean difference lies inside ``(−Δ, Δ)``.  Torch-free (numpy, scipy).

:func:`t_interval` (the two-sided t-interval of a mean, defined in :mod:`hybridsa.runs.intervals` so that
``learn`` may use it too) is re-exported here.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import stats

from hybridsa.runs.intervals import t_interval

__all__ = ["TostResult", "sem_from_ci", "t_interval", "tost"]


@dataclass(frozen=True)
class TostResult:
    """The outcome of :func:`tost`.

    Attributes:
        mean, sem, n: the paired mean difference, its standard error and the number of pairs.
        margin: the equivalence margin Δ (> 0), in the units of the differences.
        p_lower: p-value of ``H0: μ ≤ −Δ``.
        p_upper: p-value of ``H0: μ ≥ +Δ``.
        p: ``max(p_lower, p_upper)``, the TOST p-value.
        ci_low, ci_high: the (1 − 2α) t-interval of the mean (inside ``(−Δ, Δ)`` iff equivalent).
        alpha: the level of each one-sided test.
        equivalent: ``p < alpha``.
    """

    mean: float
    sem: float
    n: int
    margin: float
    p_lower: float
    p_upper: float
    p: float
    ci_low: float
    ci_high: float
    alpha: float
    equivalent: bool


def tost(
    diffs=None,
    *,
    mean: float | None = None,
    sem: float | None = None,
    n: int | None = None,
    margin: float,
    alpha: float = 0.05,
) -> TostResult:
    """TOST equivalence test of paired differences against ``±margin``.

    Args:
        diffs: per-pair differences A − B, shape ``(n,)``, n ≥ 2; or ``None`` and give the summary.
        mean, sem, n: the summary instead of ``diffs`` (sem = sample s.d. / √n).
        margin: Δ > 0, stated before looking at the data, in the units of the differences.
        alpha: level of each one-sided test (0.05 gives the usual 90 % interval criterion).

    Returns:
        :class:`TostResult`.
    """
    if not margin > 0:
        raise ValueError(f"margin must be > 0, got {margin!r}")
    if diffs is not None:
        x = np.asarray(diffs, dtype=float).ravel()
        if x.size < 2:
            raise ValueError("tost needs at least 2 paired differences")
        mean, n = float(x.mean()), int(x.size)
        sem = float(x.std(ddof=1) / math.sqrt(n))
    elif mean is None or sem is None or n is None:
        raise ValueError("give either diffs or all of mean, sem and n")
    if n < 2 or not sem >= 0:
        raise ValueError(f"need n >= 2 and sem >= 0, got n={n}, sem={sem}")
    df = n - 1
    if sem == 0:  # degenerate: every pair equal; the decision is exact
        p_lo = 0.0 if mean > -margin else 1.0
        p_hi = 0.0 if mean < margin else 1.0
    else:
        p_lo = float(stats.t.sf((mean + margin) / sem, df))
        p_hi = float(stats.t.cdf((mean - margin) / sem, df))
    half = float(stats.t.ppf(1 - alpha, df)) * sem
    p = max(p_lo, p_hi)
    return TostResult(
        float(mean),
        float(sem),
        int(n),
        float(margin),
        p_lo,
        p_hi,
        p,
        float(mean) - half,
        float(mean) + half,
        alpha,
        bool(p < alpha),
    )


def sem_from_ci(low: float, high: float, n: int, level: float = 0.95) -> float:
    """The standard error behind a reported two-sided t-interval ``[low, high]`` of ``n`` pairs."""
    return (high - low) / 2 / float(stats.t.ppf(0.5 + level / 2, n - 1))
