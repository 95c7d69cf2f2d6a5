"""Typed evidence (wmrcore.claims.evidence*): a known-answer sentence for every kind, the
deciding comparison, and the round trip through claims.json.

Each evidence object is built by hand from round numbers, so every figure in its sentence
can be checked against the numbers put in (relative differences and intervals are
``diff / mean_b``; three significant digits, ``reporting.stable``).
"""

from __future__ import annotations

import json

import pytest

from wmrcore import store
from wmrcore.claims import evidence_from_dict
from wmrcore.claims.evidence import EVIDENCE, Reading
from wmrcore.claims.evidence_checks import (
    ConvergenceEvidence,
    ConvergenceOrderEvidence,
    FractionEvidence,
    GainsRow,
    OscillationEvidence,
    OscillationRow,
    SampleSizeEvidence,
    Table1GainsEvidence,
    Table1MinimaEvidence,
)
from wmrcore.claims.evidence_orderings import (
    GroupEvidence,
    HighestEvidence,
    LowestEvidence,
    MCEPairedEvidence,
    OrderEvidence,
    SeedOrderingEvidence,
    SteadyEvidence,
)
from wmrcore.claims.evidence_sizes import (
    ImprovementEvidence,
    ImprovementPart,
    LiteralReading,
    RatioEvidence,
    SizeReading,
)
from wmrcore.outcome import Comparison, Outcome, Relation

R, P, N, U = (Outcome.REPRODUCED, Outcome.PARTLY, Outcome.NOT_REPRODUCED,
              Outcome.UNDECIDED_HERE)
LO, HI, EQ, UN = Relation.LOWER, Relation.HIGHER, Relation.EQUAL, Relation.UNDECIDED


def comp(a, b, diff, ci, rel, margin, n=20, mean_b=2.0):
    """A comparison with a cost difference ``diff`` on ``mean_b`` (relation by the rule:
    the interval against ±margin)."""
    lo, hi = ci if ci is not None else (diff, diff)
    r = (EQ if -margin < lo and hi < margin else LO if hi < -margin else
         HI if lo > margin else UN)
    return Comparison(a, b, n, mean_b + diff, mean_b, diff, ci, diff / mean_b,
                      0.001 * rel, 0.5, r, f"reason of {a} vs {b}", margin)


C3_C1 = comp("C3", "C1", 0.27, (0.26, 0.28), 13.0, 0.02)       # +13.5 %, clear of ±1 %
C3_C5 = comp("C3", "C5", 0.004, (-0.002, 0.010), 0.4, 0.02)    # equal
C3_C2 = comp("C3", "C2", -0.1, (-0.12, -0.08), -5.0, 0.02)     # lower


def _readings(*comps, outcome=N):
    return (Reading("believed", outcome, comps, {"C1": 2.0, "C3": 2.27}),
            Reading("true", N, comps), Reading("noise_free", R, comps, note=""))


def lowest():
    return LowestEvidence("C3 has the lowest cost on the sinusoid", N,
                          _readings(C3_C2, C3_C1, C3_C5), LO, "C3")


def cases():
    """(evidence, its known sentence), one per kind."""
    c5_c4 = comp("C5", "C4", -3.0, (-3.1, -2.9), -80.0, 0.05, mean_b=5.0)
    ratio_dir = comp("C4", "C3", 2.998, (2.99, 3.006), 150.0, 0.02)
    imp_dir = comp("C1", "C6", -0.0186, (-0.0196, -0.0176), -0.9, 0.015)
    steady = comp("C2", "C5", 0.0309, (0.0282, 0.0336), 30.9, 0.001)
    return [
        (lowest(),
         "The paper says C3 has the lowest cost on the sinusoid; we measured C3's cost "
         "13.5 % above C1's (95 % interval +13.0 to +14.0 %), clear of the ±1.00 % margin, "
         "so the verdict is not reproduced."),
        (HighestEvidence("C5 has the highest cost on the circles", N,
                         _readings(c5_c4), HI, "C5"),
         "The paper says C5 has the highest cost on the circles; we measured C5's cost "
         "60.0 % below C4's (95 % interval -62.0 to -58.0 %), clear of the ±1.00 % margin, "
         "so the verdict is not reproduced."),
        (GroupEvidence("C1–C3 track better than C4–C6", N, _readings(C3_C2, C3_C5), LO,
                       ("C3",), ("C2", "C5")),
         "The paper says C1–C3 track better than C4–C6; we measured 1 lower, 1 equal and "
         "0 higher among the 2 pairs of C3 against C2 and C5, the deciding one C3's cost "
         "0.200 % above C5's (95 % interval -0.100 to +0.500 %), inside the ±1.00 % "
         "within which the two count as equal, so the verdict is not reproduced."),
        (OrderEvidence("the error falls with the order", N,
                       (Reading("believed", N, (C3_C2, C3_C1)),), LO, ("C3", "C2", "C1"),
                       ("sinusoid", "curvature")),
         "The paper says the error falls with the order; we measured on the curvature, "
         "C3's cost 13.5 % above C1's (95 % interval +13.0 to +14.0 %), clear of the "
         "±1.00 % margin, so the verdict is not reproduced."),
        (MCEPairedEvidence("C1's and C2's MCE costs lie above C3's", R,
                           (Reading("paired", R, (comp("C3", "C1", -0.5, (-0.6, -0.4),
                                                       -30.0, 0.05, n=1000),)),),
                           LO, "C3", ("C1",)),
         "The paper says C1's and C2's MCE costs lie above C3's; we measured over 1,000 "
         "shared gain draws, C3's cost 25.0 % below C1's (95 % interval -30.0 to -20.0 %), "
         "clear of the ±2.50 % margin, so the verdict is reproduced."),
        (SeedOrderingEvidence("the MCE minima are ordered C3 < C2 < C1", U,
                              (Reading("paired", U, (comp("C2", "C1", 0.01, (-0.01, 0.03),
                                                          0.1, 0.02, n=100),)),),
                              LO, ("C2", "C1"), 100, 1000),
         "The paper says the MCE minima are ordered C3 < C2 < C1; we measured over 100 "
         "repeated MCEs of 1,000 trials each, C2's minimum 0.500 % above C1's (95 % "
         "interval -0.500 to +1.50 %), across the edge of the ±1.00 % margin, so the "
         "verdict is undecided here."),
        (SteadyEvidence("C1–C3 track the circles with a lower error", N, ("C2",), ("C5",),
                        20.0, ("1.5", "2.5"),
                        ((Reading("believed", N, (steady,)),),
                         (Reading("believed", R, (comp("C2", "C5", -0.01, (-0.012, -0.008),
                                                       -10.0, 0.001),)),)),
                        {"1.5": {"C2": 3.0}, "2.5": {"C2": 4.0}}),
         "The paper says C1–C3 track the circles with a lower error; we measured on the "
         "1.5 m circle, C2's steady-state error 30.9 mm above C5's (95 % interval +28.2 to "
         "+33.6 mm), clear of the ±1.00 mm margin (per circle: not reproduced on R 1.5 and "
         "reproduced on R 2.5), so the verdict is not reproduced."),
        (RatioEvidence("C3's cost is 40 % lower than C4's", P, "C4", "C3",
                       {"A": 1.4, "B": 1.6667}, 0.1, HI,
                       (SizeReading("believed/axle", 2.498, (2.496, 2.5004), ratio_dir,
                                    (HI, HI), P),),
                       {"1.5": (1.99, (1.98, 1.99))},
                       LiteralReading("C", 2.5, 0.1, EQ)),
         "The paper says C3's cost is 40 % lower than C4's; we measured C4/C3 = 2.50 (95 % "
         "interval 2.50 to 2.50), above the claimed 1.4 ± 0.1 and 1.67 ± 0.1, with C4 "
         "clearly costlier than C3, so the verdict is partly."),
        (ImprovementEvidence("the errors improve by up to 20 %", P, 0.2, 0.05,
                             (ImprovementPart("sinusoid", "C1", "C6", 0.009, (0.0085, 0.0095),
                                              imp_dir, LO, P),
                              ImprovementPart("curvature", "C1", "C6", 0.0, (-0.001, 0.001),
                                              comp("C1", "C6", 0.0, (-0.001, 0.001), 0.0,
                                                   0.02), LO, N))),
         "The paper says the errors improve by up to 20 %; we measured the largest "
         "RMS-error improvement, 0.900 % (95 % interval 0.850 to 0.950 %), of C1 over C6 "
         "on the sinusoid, below the claimed 20 ± 5 %, with C1 clearly cheaper than C6, so "
         "the verdict is partly."),
        (Table1MinimaEvidence("Table 1's minima are C1 0.173, C2 0.124 and C3 0.072", N,
                              {"C1": 2.0, "C2": 2.0, "C3": 2.0},
                              {"C1": 0.2, "C2": 0.1, "C3": 0.05}, 0.2),
         "The paper says Table 1's minima are C1 0.173, C2 0.124 and C3 0.072; we measured "
         "minima of C1 2.00, C2 2.00 and C3 2.00, up to 40.0 times the paper's, with ratios to "
         "C1 of 1.00 and 1.00 against the paper's 0.500 and 0.250 (±20 % allowed), so the "
         "verdict is not reproduced."),
        (Table1GainsEvidence("Table 1's gains are the best gains", N,
                             (GainsRow("C1", 2.02, 2.0, {"kpsi": (0.5, 4.5)}),
                              GainsRow("C2", 4.0, 2.0, {"kx": (1.0, 2.0)})), 0.05),
         "The paper says Table 1's gains are the best gains; we measured a cost at Table 1's "
         "gains, on the MCE's own setting, against our MCE minimum, of 1.00 % above it (C1) "
         "and 100 % above it (C2) (allowed: within 5 % of it), so the verdict is not "
         "reproduced."),
        (FractionEvidence("in general all of C2's costs lie under C1's minimum", P, "C2",
                          "C1", 1000, 2.31, 0.6, 0.1, 0.01, 0.001, 0.9, 0.5),
         "The paper says in general all of C2's costs lie under C1's minimum; we measured "
         "60.0 % of the 1,000 C2 trials under C1's minimum of 2.31 by at least 1 % and 1 mm "
         "RMS, and 10.0 % within those thresholds of it (90 % needed, 50 % for partly), so "
         "the verdict is partly."),
        (SampleSizeEvidence("eq. 20 asks for 1,000 simulations", N, 656, 1000, 0.01, 0.007,
                            0.00089),
         "The paper says eq. 20 asks for 1,000 simulations; we computed N = 656 from eq. 20 "
         "at δ = 0.01 and ε = 0.007, while 1,000 simulations correspond to δ = 0.000890 "
         "(1,000 ≥ 656: the paper's sample still suffices), so the verdict is not "
         "reproduced."),
        (ConvergenceEvidence("every tracking error converges exponentially", R, 12, 12, 12,
                             {"C1": 1.0, "C2": 0.935}, (), {}, 0.95),
         "The paper says every tracking error converges exponentially; we measured 12 of 12 "
         "runs converging and 12 of 12 decaying log-linearly (R² ≥ 0.95), the slowest at "
         "0.935 per second (C2), so the verdict is reproduced."),
        (ConvergenceOrderEvidence("higher orders converge faster", P,
                                  {"C1": (1.0,), "C2": (2.0,), "C3": (3.0,)}, True,
                                  {"sinusoid/all": {"C1": 3.0, "C2": 3.0, "C3": 3.0}},
                                  {"sinusoid/all": False}, 0.5, ("C3", "C2", "C1")),
         "The paper says higher orders converge faster; we measured perturbation slopes of "
         "1.00, 2.00 and 3.00 for C1, C2 and C3 (n + 1 expected: part A holds) and the entry "
         "into the 5 cm tube in the order C3 < C2 < C1 in 0 of 1 runs (part B fails), so "
         "the verdict is partly."),
        (OscillationEvidence("no controller oscillates", N,
                             (OscillationRow("C1", 0.1, 0.0, 0.01, 0.03, 1.0, R),
                              OscillationRow("C4", 9.0, 0.2, 0.5, 3.3, 110.0, N)),
                             0.03, 20.0, 0.01, 2.0),
         "The paper says no controller oscillates; we measured C4 failing the test (20.0 % "
         "of the commands at a velocity limit and a turn-rate variation 110 times the "
         "reference's, over t ≥ 20 s without noise; allowed: 1 % and 2 times), so the "
         "verdict is not reproduced."),
    ]


@pytest.mark.parametrize("ev, sentence", cases(), ids=lambda x: getattr(x, "kind", ""))
def test_known_sentence_of_each_kind(ev, sentence):
    assert ev.sentence() == sentence
    assert "\n" not in ev.reason() and len(ev.reason()) <= 200
    for banned in ("kpsi", "direction:", "?", "× 10³ %", "CPhi", "+-"):
        assert banned not in ev.sentence()


def test_every_kind_has_a_known_sentence():
    assert {type(ev).kind for ev, _ in cases()} == set(EVIDENCE)


@pytest.mark.parametrize("ev, sentence", cases(), ids=lambda x: getattr(x, "kind", ""))
def test_evidence_reads_back_as_the_same_object(ev, sentence):
    """claims.json stores the evidence with its kind; reading it back gives an equal
    object of the same class, which words itself the same."""
    text = json.dumps(store.to_jsonable(ev.as_dict()), sort_keys=True)
    back = evidence_from_dict(json.loads(text))
    assert type(back) is type(ev) and back == ev and back.sentence() == sentence


def test_deciding_comparison_of_an_ordering():
    """Refuted: among the comparisons against it (higher or equal), the one least in its
    favour (C3 13.5 % above C1, not the equal C3 vs C5); undecided: the undecided one;
    reproduced: the closest call."""
    ev = lowest()
    assert ev.deciding is C3_C1
    und = comp("C3", "C4", -0.01, (-0.03, 0.01), -1.0, 0.02)
    ev_u = LowestEvidence("x", U, _readings(C3_C2, und, outcome=U), LO, "C3")
    assert ev_u.deciding is und
    close = comp("C3", "C6", -0.05, (-0.06, -0.04), -2.0, 0.02)
    ev_r = LowestEvidence("x", R, _readings(C3_C2, close, outcome=R), LO, "C3")
    assert ev_r.deciding is close
    s = ev.summary()
    assert s["pair"] == ["C3", "C1"] and s["effect"] == pytest.approx(0.135)
    assert s["band"] == [[pytest.approx(-0.01), pytest.approx(0.01)]]


def test_unknown_kind_is_refused():
    with pytest.raises(ValueError, match="unknown kind"):
        evidence_from_dict({"kind": "horoscope"})
    d = lowest().as_dict()
    del d["readings"]
    with pytest.raises(ValueError, match="lacks readings"):
        evidence_from_dict(d)
