"""The numbers of a paired difference on synthetic pairs with a known difference
(wmrcore.paired): means, the Student-t interval, the relative and RMS differences."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from wmrcore import paired

TF = 60.0


def _pairs(mean_b, delta, noise, n=20, seed=0):
    rng = np.random.default_rng(seed)
    common = rng.normal(0.0, 1.0, n)          # shared by both: cancels in the pairs
    b = mean_b + 0.5 * common
    a = b + delta + noise * rng.normal(0.0, 1.0, n)
    return a, b


def test_difference_against_closed_forms():
    a, b = _pairs(2.0, -0.2, 0.01)
    d = paired.compare(a, b, a="X", b="Y", duration=TF)
    assert (d.a, d.b, d.n_pairs, d.duration, d.level) == ("X", "Y", 20, TF, 0.95)
    assert d.diff == pytest.approx(np.mean(a - b))
    assert d.rel == pytest.approx(np.mean(a - b) / np.mean(b))
    # closed-form RMS difference: sqrt(2C/tf) per pair, then averaged
    assert d.rms_diff == pytest.approx(np.mean(np.sqrt(2 * a / TF) - np.sqrt(2 * b / TF)))
    assert d.frac_a_lower == 1.0 and d.ci[1] < 0


def test_student_t_interval_matches_scipy():
    from scipy import stats
    a, b = _pairs(2.0, -0.05, 0.05, n=12, seed=3)
    dd = a - b
    lo, hi = stats.t.interval(0.95, len(dd) - 1, loc=dd.mean(), scale=stats.sem(dd))
    assert paired.compare(a, b, duration=TF).ci == pytest.approx((lo, hi), rel=1e-12)
    lo9, hi9 = stats.t.interval(0.9, len(dd) - 1, loc=dd.mean(), scale=stats.sem(dd))
    assert paired.compare(a, b, duration=TF, level=0.9).ci == pytest.approx((lo9, hi9),
                                                                          rel=1e-12)
    m, ci = paired.mean_interval(dd, 0.95)
    assert m == pytest.approx(dd.mean()) and ci == pytest.approx((lo, hi), rel=1e-12)
    assert paired.mean_interval([2.5], 0.95) == (2.5, None)


def test_single_pair_has_no_interval_and_rms_scale_needs_no_duration():
    d = paired.compare([1.0], [1.1], duration=TF)
    assert d.ci is None and d.n_pairs == 1 and d.diff == pytest.approx(-0.1)
    r = paired.compare([0.010, 0.011], [0.020, 0.021], scale="rms")
    assert r.rms_diff == pytest.approx(-0.010) and r.duration is None


def test_bad_input():
    with pytest.raises(ValueError, match="paired"):
        paired.compare([1.0, 2.0], [1.0], duration=TF)
    with pytest.raises(ValueError, match="finite"):
        paired.compare([np.nan], [1.0], duration=TF)
    with pytest.raises(ValueError, match="duration"):
        paired.compare([1.0], [1.0])
    with pytest.raises(ValueError, match="scale"):
        paired.compare([1.0], [1.0], scale="log")
    with pytest.raises(ValueError, match="level"):
        paired.compare([1.0], [1.0], duration=TF, level=1.0)


@given(st.lists(st.floats(0.01, 100.0), min_size=2, max_size=30), st.floats(0.5, 2.0))
def test_antisymmetric(b, factor):
    b = np.array(b)
    a = b * factor
    ab = paired.compare(a, b, duration=TF)
    ba = paired.compare(b, a, duration=TF)
    assert ab.diff == pytest.approx(-ba.diff)
    assert ab.rms_diff == pytest.approx(-ba.rms_diff)
    assert ab.ci == pytest.approx((-ba.ci[1], -ba.ci[0]))
