"""TOST: worked values, both directions of the verdict, and the summary form; the t-interval of a mean."""

import itertools

import numpy as np
import pytest
from scipy import stats

from hybridsa.experiments.equivalence import sem_from_ci, t_interval, tost


def test_tost_worked_by_hand():
    # mean 0.1, sem 0.2, n 26 (df 25), margin 0.5: t_lo = 3.0, t_hi = -2.0
    r = tost(mean=0.1, sem=0.2, n=26, margin=0.5)
    assert r.p_lower == pytest.approx(stats.t.sf(3.0, 25))
    assert r.p_upper == pytest.approx(stats.t.cdf(-2.0, 25))
    assert r.p == pytest.approx(max(r.p_lower, r.p_upper))
    assert r.equivalent  # p = 0.028 < 0.05
    assert r.ci_high == pytest.approx(0.1 + stats.t.ppf(0.95, 25) * 0.2)


def test_tost_fails_when_the_interval_crosses_the_margin():
    r = tost(mean=0.2, sem=3.4, n=500, margin=4.6)  # a wide interval around ~0 is not equivalence
    assert not r.equivalent and r.ci_high > 4.6


def test_tost_from_raw_differences_matches_the_summary_form():
    rng = np.random.default_rng(0)
    d = rng.normal(0.01, 0.1, size=400)
    a = tost(d, margin=0.05)
    b = tost(mean=d.mean(), sem=d.std(ddof=1) / np.sqrt(d.size), n=d.size, margin=0.05)
    assert a == b and a.equivalent
    assert not tost(d + 0.2, margin=0.05).equivalent  # a real shift is not equivalent


def test_interval_inside_margin_iff_equivalent():
    for mean in np.linspace(-1, 1, 21):
        r = tost(mean=mean, sem=0.1, n=50, margin=0.5)
        assert r.equivalent == (-0.5 < r.ci_low and r.ci_high < 0.5)


def test_sem_from_ci_round_trip_and_bad_input():
    sem = 1.3
    half = stats.t.ppf(0.975, 499) * sem
    assert sem_from_ci(0.5 - half, 0.5 + half, 500) == pytest.approx(sem)
    with pytest.raises(ValueError):
        tost(mean=0.0, sem=1.0, n=10, margin=0.0)
    with pytest.raises(ValueError):
        tost(mean=0.0, n=10, margin=1.0)


def test_t_interval_matches_scipy_and_is_nan_for_one_value():
    x = np.array([2.0, 3.5, 1.25, 4.0, 2.75, 3.0, 0.5])
    for level in (0.95, 0.9, 0.99):
        mean, low, high = t_interval(x, level)
        want = stats.t.interval(level, len(x) - 1, loc=x.mean(), scale=stats.sem(x))
        assert mean == pytest.approx(2.428571428571428, abs=1e-12)
        assert low == pytest.approx(want[0], abs=1e-12) and high == pytest.approx(want[1], abs=1e-12)
        assert low < mean < high
    assert t_interval(x.tolist()) == t_interval(x)  # a list is a sample too
    mean, low, high = t_interval([7.0])
    assert mean == 7.0 and np.isnan(low) and np.isnan(high)


def test_t_interval_is_wider_at_a_higher_level_and_narrower_with_more_data():
    rng = np.random.default_rng(1)
    x = rng.normal(0.0, 1.0, size=50)
    widths = [hi - lo for _, lo, hi in (t_interval(x, level) for level in (0.5, 0.9, 0.95, 0.99))]
    assert all(a < b for a, b in itertools.pairwise(widths)), widths
    _, lo4, hi4 = t_interval(np.tile(x, 4))  # the same spread, four times the values: under half as wide
    assert hi4 - lo4 < widths[2] / 2
