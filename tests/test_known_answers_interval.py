"""Known answers of the Student-t interval (wmrcore.paired): ``mean_interval`` and the
interval of ``compare`` on hand-built samples, against numbers worked out by hand, against
the printed table of Student's t quantiles and against scipy's paired t test.

Every "decided" or "equal" of the claims rests on this interval; a wrong number of
degrees of freedom (``n + 30`` instead of ``n - 1`` narrows a 20-member interval by 4 %)
must fail here.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import stats

from wmrcore import paired

#: Two-sided 95 % quantiles t_{0.975, ν} as printed in statistical tables
#: (e.g. NIST/SEMATECH e-Handbook, Table 1.3.6.7.2), typed in, not computed.
T975 = {4: 2.776, 7: 2.365, 19: 2.093}


def _hand_sample() -> tuple[np.ndarray, float, float]:
    """x = 1 … 5: mean 3, s² = (4 + 1 + 0 + 1 + 4)/4 = 2.5."""
    return np.array([1.0, 2.0, 3.0, 4.0, 5.0]), 3.0, math.sqrt(2.5)


def _twenty() -> tuple[np.ndarray, np.ndarray]:
    """Twenty hand-built pairs (the ensemble size of the experiments)."""
    b = np.array([2.10, 1.95, 2.30, 2.05, 1.80, 2.45, 2.20, 1.90, 2.15, 2.00,
                  2.35, 1.85, 2.25, 2.40, 1.75, 2.05, 2.10, 1.95, 2.30, 2.20])
    d = np.array([-0.12, -0.05, -0.20, 0.03, -0.08, -0.15, -0.01, -0.10, -0.06, -0.09,
                  -0.18, 0.02, -0.07, -0.11, -0.04, -0.13, -0.02, -0.09, -0.14, -0.05])
    return b + d, b


def test_mean_interval_by_hand():
    x, m, s = _hand_sample()
    mean, (lo, hi) = paired.mean_interval(x, 0.95)
    # half-width t_{0.975,4} · s / sqrt(5) = 2.776 · 1.5811 / 2.2361 = 1.963
    half = T975[4] * s / math.sqrt(5)
    assert mean == m
    assert 0.5 * (hi - lo) == pytest.approx(half, rel=2e-4)      # table: 4 digits
    assert 0.5 * (hi - lo) == pytest.approx(1.963, abs=1e-3)
    assert 0.5 * (lo + hi) == pytest.approx(m, abs=1e-15)


@pytest.mark.parametrize("n", [5, 8, 20])
def test_mean_interval_uses_n_minus_1_degrees_of_freedom(n):
    rng = np.random.default_rng(n)
    x = rng.normal(1.0, 0.3, n)
    mean, (lo, hi) = paired.mean_interval(x, 0.95)
    closed = stats.t.ppf(0.975, n - 1) * x.std(ddof=1) / math.sqrt(n)
    assert mean == pytest.approx(x.mean(), rel=1e-15)
    assert 0.5 * (hi - lo) == pytest.approx(closed, rel=1e-12)
    if n - 1 in T975:
        assert 0.5 * (hi - lo) == pytest.approx(T975[n - 1] * x.std(ddof=1) / math.sqrt(n),
                                                rel=3e-4)
    # scipy's one-sample t test gives the same interval
    ci = stats.ttest_1samp(x, 0.0).confidence_interval(0.95)
    assert (lo, hi) == pytest.approx((ci.low, ci.high), rel=1e-12)


def test_mean_interval_level_is_two_sided():
    x, m, s = _hand_sample()
    _, (lo, hi) = paired.mean_interval(x, 0.90)
    # 90 %: t_{0.95,4} = 2.132 (table)
    assert 0.5 * (hi - lo) == pytest.approx(2.132 * s / math.sqrt(5), rel=3e-4)


def test_mean_interval_of_one_value_has_none():
    assert paired.mean_interval([4.2], 0.95) == (4.2, None)


def test_compare_interval_against_scipy_paired_t_test():
    a, b = _twenty()
    d = paired.compare(a, b, duration=60.0)
    ref = stats.ttest_rel(a, b).confidence_interval(0.95)
    assert d.n_pairs == 20
    assert d.diff == pytest.approx(np.mean(a - b), rel=1e-14)
    assert d.ci == pytest.approx((ref.low, ref.high), rel=1e-12)
    # and the printed quantile t_{0.975,19} = 2.093
    half = T975[19] * np.std(a - b, ddof=1) / math.sqrt(20)
    assert 0.5 * (d.ci[1] - d.ci[0]) == pytest.approx(half, rel=3e-4)


def test_compare_and_mean_interval_give_the_same_interval():
    a, b = _twenty()
    d = paired.compare(a, b, duration=60.0, level=0.95)
    m, ci = paired.mean_interval(a - b, 0.95)
    assert m == pytest.approx(d.diff, rel=1e-14)
    assert ci == pytest.approx(d.ci, rel=1e-12)
