"""The two-sided t-interval of a mean: the one place every summary, table and benchmark computes it.

It lives in ``runs`` (below ``learn`` and ``experiments``) so that both may import it; it is re-exported
by :mod:`hybridsa.experiments.equivalence`. Torch-free (numpy, scipy).
"""

from __future__ import annotations

import math

import numpy as np
from scipy import stats


def t_interval(x, level: float = 0.95) -> tuple[float, float, float]:
    """The mean of a sample and its two-sided Student-t interval at ``level``.

    ``half = t_{(1 + level)/2, n-1} · s / √n`` with ``s`` the sample standard deviation (ddof = 1).

    Args:
        x: the sample, shape ``(n,)`` (anything ``np.asarray`` turns into a 1-D float array).
        level: the two-sided coverage, in (0, 1); 0.95 is the usual 95 % interval.

    Returns:
        ``(mean, low, high)``, three floats; ``low`` and ``high`` are nan for ``n < 2`` (and the mean
        is nan for ``n = 0``).
    """
    x = np.asarray(x, dtype=float)
    n = len(x)
    mean = float(np.mean(x)) if n else float("nan")
    if n < 2:
        return mean, float("nan"), float("nan")
    half = float(stats.t.ppf(0.5 + level / 2, n - 1)) * float(np.std(x, ddof=1)) / math.sqrt(n)
    return mean, mean - half, mean + half
