"""The one interval rule and the one combine() (wmrcore.outcome) on known answers."""

from __future__ import annotations

import math

import numpy as np
import pytest

from wmrcore.outcome import Comparison, IntervalRule, Outcome, Relation, combine, finding
from wmrcore.reporting import stable

TF = 60.0
R, P, N, U = (Outcome.REPRODUCED, Outcome.PARTLY, Outcome.NOT_REPRODUCED,
              Outcome.UNDECIDED_HERE)
RULE = IntervalRule()


def _cost_pairs(mean_b, diffs):
    b = np.full(len(diffs), mean_b) + np.linspace(0, 0.01, len(diffs))
    return b + np.asarray(diffs), b


def test_margin_closed_form():
    """The margin is the larger of 1 % of b̄ and the cost that 1 mm of RMS error adds at
    b̄ (½ t_f ((RMS + 1 mm)² − RMS²)); on the RMS scale the floor itself."""
    rms_b = math.sqrt(2 * 2.0 / TF)
    assert RULE.margin(2.0, TF) == pytest.approx(max(0.02, 0.5 * TF * ((rms_b + 1e-3) ** 2
                                                                       - rms_b ** 2)))
    small = 0.01                      # 1 % is 1e-4; the floor's cost is larger
    rms_s = math.sqrt(2 * small / TF)
    assert RULE.margin(small, TF) == pytest.approx(0.5 * TF * ((rms_s + 1e-3) ** 2
                                                               - rms_s ** 2))
    assert RULE.margin(0.2, None) == pytest.approx(2e-3)
    assert RULE.margin(0.05, None) == pytest.approx(1e-3)


@pytest.mark.parametrize("lo, hi, want", [
    (-0.5, 0.5, Relation.EQUAL), (-2.0, -1.5, Relation.LOWER), (1.5, 2.0, Relation.HIGHER),
    (0.5, 1.5, Relation.UNDECIDED), (-1.5, -0.5, Relation.UNDECIDED),
    (-1.0, 0.5, Relation.UNDECIDED),          # on the edge: not inside
])
def test_classify_three_ways(lo, hi, want):
    assert IntervalRule.classify(lo, hi, 0.0, 1.0) == want
    # the same test around a claimed value: a size against its band
    assert IntervalRule.classify(lo + 2.5, hi + 2.5, 2.5, 1.0) == want


def test_interval_rule_on_pairs():
    a, b = _cost_pairs(2.0, [0.001, -0.001] * 5)
    c = RULE.compare(a, b, duration=TF)
    assert c.relation == Relation.EQUAL and c.margin == pytest.approx(RULE.margin(b.mean(), TF))
    a, b = _cost_pairs(2.0, [-0.3, -0.31] * 5)
    assert RULE.compare(a, b, duration=TF).relation == Relation.LOWER
    a, b = _cost_pairs(2.0, [0.3, 0.31] * 5)
    assert RULE.compare(a, b, duration=TF).relation == Relation.HIGHER
    a, b = _cost_pairs(2.0, [-0.1, 0.2] * 5)        # mean 0.05, interval across ±Δ
    assert RULE.compare(a, b, duration=TF).relation == Relation.UNDECIDED
    # a single run: the point decides
    assert RULE.compare([2.0], [2.005], duration=TF).relation == Relation.EQUAL
    assert RULE.compare([1.5], [2.0], duration=TF).relation == Relation.LOWER


def test_threshold_and_floor_move_the_relation():
    a, b = np.array([1.0]), np.array([1.1])       # 9.1 % apart, RMS 8.9 mm apart
    assert RULE.compare(a, b, duration=TF).relation == Relation.LOWER
    assert IntervalRule(rel_min=0.095).compare(a, b, duration=TF).relation == Relation.EQUAL
    assert IntervalRule(floor_rms=0.01).compare(a, b, duration=TF).relation == Relation.EQUAL


def test_a_number_moved_by_1e_6_relative_prints_the_same_reason():
    """Reasons print 3 significant digits (reporting.stable): a difference in the 7th
    digit, as between two machines, leaves the sentence as it was; the fields keep it."""
    rng = np.random.default_rng(0)
    for _ in range(10):
        b = 2.0 + 0.5 * rng.normal(size=20)
        a = b - 0.2 + 0.05 * rng.normal(size=20)
        c = RULE.compare(a, b, a="X", b="Y", duration=TF)
        moved = RULE.compare(a * (1 + 1e-6), b, a="X", b="Y", duration=TF)
        assert moved.diff != c.diff and moved.reason == c.reason
        assert f"X is {stable(100 * abs(c.rel))} % lower than Y" in c.reason
        assert f"[{stable(c.ci[0])}, {stable(c.ci[1])}]" in c.reason


def test_comparison_round_trip():
    c = RULE.compare([1.0, 1.2, 1.1], [1.3, 1.4, 1.5], a="C3", b="C1", duration=TF)
    back = Comparison.from_dict(c.as_dict())
    assert back == c and isinstance(back.relation, Relation)
    assert c.as_dict()["relation"] == str(c.relation)


# ------------------------------------------------------------------------- combine


@pytest.mark.parametrize("found, want", [
    ([Relation.LOWER, Relation.LOWER], R),
    ([Relation.LOWER, Relation.HIGHER], N),
    ([Relation.LOWER, Relation.EQUAL], N),            # equal refutes an ordering
    ([Relation.LOWER, Relation.UNDECIDED], U),
    ([Relation.UNDECIDED, Relation.EQUAL], N),
])
def test_combine_intersection_union(found, want):
    assert combine(found, want=Relation.LOWER) == want


@pytest.mark.parametrize("direction, number, want", [
    (Relation.HIGHER, Relation.EQUAL, R),       # direction as claimed, size inside a band
    (Relation.HIGHER, Relation.HIGHER, P),      # direction as claimed, size disjoint
    (Relation.HIGHER, Relation.LOWER, P),
    (Relation.HIGHER, Relation.UNDECIDED, U),   # size across a band's edge
    (Relation.EQUAL, Relation.HIGHER, N),       # direction equal
    (Relation.LOWER, Relation.EQUAL, N),        # direction reversed
    (Relation.UNDECIDED, Relation.HIGHER, U),   # direction undecided
])
def test_combine_direction_and_number(direction, number, want):
    """The erratum v3.1 of the size claims, as a truth table."""
    assert combine([direction], want=Relation.HIGHER, number=[number]) == want


@pytest.mark.parametrize("parts, want_all, want_any", [
    ([R, R], R, R), ([R, N], N, R), ([P, N], N, P), ([U, N], N, U), ([P, U], U, U),
    ([P, R], P, R), ([N, N], N, N),
])
def test_combine_all_and_any(parts, want_all, want_any):
    assert combine(parts) == want_all
    assert combine(parts, need="any") == want_any


def test_combine_refuses():
    with pytest.raises(ValueError, match="empty"):
        combine([])
    with pytest.raises(ValueError, match="need"):
        combine([R], need="some")
    with pytest.raises(ValueError, match="want"):
        finding(Relation.LOWER)
    with pytest.raises(ValueError, match="cannot combine"):
        combine([Outcome.PENDING])


# ------------------------------------------------------------------------ statements


def test_lowest_group_chain_standing():
    base = np.linspace(1.0, 2.0, 10)
    vals = {"C3": base, "C1": base + 0.3, "C2": base + 0.2 + 1e-3 * np.arange(10)}
    verdict, comps = RULE.lowest(vals, "C3", duration=TF)
    assert verdict == R and [c.b for c in comps] == ["C1", "C2"]
    assert RULE.lowest({**vals, "C2": base - 0.3}, "C3", duration=TF)[0] == N
    assert RULE.lowest({**vals, "C2": base + 1e-4}, "C3", duration=TF)[0] == N   # equal
    assert RULE.lowest(vals, "C1", highest=True, duration=TF)[0] == R
    g, comps = RULE.group({"A": base, "B": base + 0.5, "C": base - 0.5}, ["A"], ["B", "C"],
                          duration=TF)
    assert g == N and [c.relation for c in comps] == [Relation.LOWER, Relation.HIGHER]
    ch, comps = RULE.chain({"C3": base, "C2": base + 0.2, "C1": base + 0.5},
                           ["C3", "C2", "C1"], duration=TF)
    assert ch == R and [(c.a, c.b) for c in comps] == [("C3", "C2"), ("C2", "C1")]
    st = RULE.standing({"C1": base + 1e-4, "C3": base, "C4": base + 0.5}, duration=TF)
    assert (st.lowest, st.equal, st.undecided) == ("C3", ("C3", "C1"), ())
    assert st.outcome == N and st.comparisons["C4"].relation == Relation.HIGHER
    with pytest.raises(ValueError, match="no values"):
        RULE.lowest({"C1": [1.0]}, "C3", duration=TF)


def test_size_against_bands():
    bands = [(1.4, 0.1), (1.6667, 0.1)]
    assert RULE.size((1.42, 1.45), bands) == (Relation.EQUAL, Relation.LOWER)
    assert RULE.size((2.496, 2.500), bands) == (Relation.HIGHER, Relation.HIGHER)
    assert RULE.size((1.52, 1.54), bands) == (Relation.HIGHER, Relation.LOWER)  # between
    assert RULE.size((1.45, 1.55), bands)[0] == Relation.UNDECIDED
    with pytest.raises(ValueError, match="bands"):
        RULE.size((1.0, 1.0), [])


def test_bad_rule():
    with pytest.raises(ValueError, match="level"):
        IntervalRule(level=1.0)
    with pytest.raises(ValueError, match="rel_min"):
        IntervalRule(rel_min=-0.01)
