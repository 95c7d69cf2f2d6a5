"""Known answers of every criterion kind on hand-built result files (criteria v3 with its
erratum v3.1), and the two verdicts v2 misfiled as ties.

The hand-built cost tables are deterministic: member ``i`` of every controller shares a
centred common term (the pairs), and the controller under test gets a fixed ±jitter, so
each paired difference has an exactly known mean and interval.  With costs near 2.0 over
60 s the interval rule's margin is 1 % of 2.0 = 0.02 (the 1 mm floor gives 0.0155).
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from scipy import stats

from wmrcore import store
from wmrcore.claims import versions
from wmrcore.experiments.costs import CostRow, write_cost_table
from wmrcore.outcome import Comparison, Outcome, Relation

V3 = versions.load_version("v3")
RULE3 = V3.rule()
CTRLS = ("C1", "C2", "C3", "C4", "C5", "C6")
TF = 60.0
N = 10
COMMON = 0.3 * (np.arange(N) - (N - 1) / 2) / N          # centred: mean exactly 0
JITTER = 1e-3 * (-1.0) ** np.arange(N)                     # mean exactly 0


def _members(m, who_jitter):
    return m + COMMON + (JITTER if who_jitter else 0.0)


def _rows(exp, case, means, *, jitter=("C3",), rms_scale=1e-2, extra=None):
    """Rows of one case: ensemble members (believed and true the same), the noise-free
    run at the means, the reference's duration and turn-rate variation."""
    rows = [CostRow(exp, case, "mce", "reference", "noise_free", "duration", TF),
            CostRow(exp, case, "mce", "reference", "noise_free", "ref_tv_r", 0.03)]
    for c, m in means.items():
        v = _members(m, c in jitter)
        for i in range(N):
            for q in ("cost_true", "cost_believed"):
                rows.append(CostRow(exp, case, "mce", c, str(i), q, float(v[i])))
            for q in ("rms_ss_true", "rms_ss_believed"):
                rows.append(CostRow(exp, case, "mce", c, str(i), q, float(v[i]) * rms_scale))
        rows.append(CostRow(exp, case, "mce", c, "noise_free", "cost_true", float(np.mean(v))))
        rows.append(CostRow(exp, case, "mce", c, "noise_free", "rms_ss_true",
                            float(np.mean(v)) * rms_scale))
        rows.append(CostRow(exp, case, "mce", c, "noise_free", "tube_entry_true", 3.0))
        for q, x in (extra or {}).get(c, {}).items():
            rows.append(CostRow(exp, case, "mce", c, "noise_free", q, float(x)))
    return rows


def _write(tmp_path, exp, rows):
    write_cost_table(tmp_path / f"experiment_costs_{exp}.csv", rows, {}, None)


def _v3(tmp_path, cid):
    return V3.by_id(cid).evaluate(tmp_path, RULE3)


BASE = {c: 2.0 for c in CTRLS}


# ------------------------------------------------------------------- orderings


@pytest.mark.parametrize("c3, want", [
    (1.6, Outcome.REPRODUCED),            # decided lower against all five
    (2.4, Outcome.NOT_REPRODUCED),        # decided higher
    (1.999, Outcome.NOT_REPRODUCED),      # equal within ±0.02: the ordering is refuted
    (1.98, Outcome.UNDECIDED_HERE),       # interval [-0.0208, -0.0192] across -0.02
])
def test_lowest(tmp_path, c3, want):
    _write(tmp_path, "sinusoid", _rows("sinusoid", "all", {**BASE, "C3": c3}))
    v = _v3(tmp_path, "sinusoid_c3_lowest")
    assert v.verdict == want
    assert len(v.comparisons) == 5 and all(isinstance(c, Comparison) for c in v.comparisons)
    assert v.record["verdict"] == want and v.record["pair"][0] == "C3"


def test_lowest_undecided_interval_is_the_t_interval():
    """The undecided case above, by hand: t(0.975, 9) · sd / sqrt(10) of the jitter."""
    a = _members(1.98, True)
    b = _members(2.0, False)
    c = RULE3.compare(a, b, duration=TF)
    half = stats.t.ppf(0.975, N - 1) * np.std(JITTER, ddof=1) / np.sqrt(N)
    assert c.ci == pytest.approx((-0.02 - half, -0.02 + half), abs=1e-12)
    assert c.margin == pytest.approx(0.02, rel=1e-12)
    assert c.relation == Relation.UNDECIDED


@pytest.mark.parametrize("c5, want", [(2.4, Outcome.REPRODUCED), (1.6, Outcome.NOT_REPRODUCED),
                                      (2.001, Outcome.NOT_REPRODUCED),
                                      (2.02, Outcome.UNDECIDED_HERE)])
def test_highest(tmp_path, c5, want):
    _write(tmp_path, "curvature", _rows("curvature", "sum", {**BASE, "C5": c5}, jitter=("C5",)))
    assert _v3(tmp_path, "curvature_c5_worst").verdict == want


@pytest.mark.parametrize("better, want", [
    (1.5, Outcome.REPRODUCED), (2.5, Outcome.NOT_REPRODUCED), (2.0005, Outcome.NOT_REPRODUCED),
    (1.98, Outcome.UNDECIDED_HERE)])
def test_group(tmp_path, better, want):
    means = {**BASE, "C1": better, "C2": better, "C3": better}
    _write(tmp_path, "sinusoid", _rows("sinusoid", "all", means, jitter=("C1", "C2", "C3")))
    assert _v3(tmp_path, "sinusoid_group").verdict == want


def test_group_some_in_favour_is_undecided_not_partly(tmp_path):
    """Intersection–union: v2's 'partly' for a group with some pairs decided is gone."""
    means = {**BASE, "C1": 1.5, "C2": 1.5, "C3": 1.9801}   # C3: 0.995 % below: a v2 tie
    _write(tmp_path, "sinusoid", _rows("sinusoid", "all", means))
    assert _v3(tmp_path, "sinusoid_group").verdict == Outcome.UNDECIDED_HERE


@pytest.mark.parametrize("chain, want", [
    ((1.6, 1.8, 2.0), Outcome.REPRODUCED), ((2.2, 2.1, 2.0), Outcome.NOT_REPRODUCED),
    ((1.9995, 2.0, 2.0), Outcome.NOT_REPRODUCED), ((1.98, 2.0, 2.4), Outcome.UNDECIDED_HERE)])
def test_order_effect(tmp_path, chain, want):
    for exp, case in (("sinusoid", "all"), ("curvature", "sum")):
        means = {**BASE, "C3": chain[0], "C2": chain[1], "C1": chain[2]}
        _write(tmp_path, exp, _rows(exp, case, means))
    assert _v3(tmp_path, "order_effect_experiments").verdict == want


@pytest.mark.parametrize("better, want", [
    (1.0, Outcome.REPRODUCED), (3.0, Outcome.NOT_REPRODUCED), (1.9999, Outcome.NOT_REPRODUCED)])
def test_steady_group(tmp_path, better, want):
    """On RMS errors: 10 mm against 20 mm is decided, 20 against 20 equal (margin 1 mm)."""
    rows = []
    for case in ("1.5", "2.5", "3.5"):
        means = {**BASE, "C1": better, "C2": better, "C3": better}
        rows += _rows("curvature", case, means, jitter=())
    _write(tmp_path, "curvature", rows)
    v = _v3(tmp_path, "curvature_steady_state")
    assert v.verdict == want


def test_steady_group_equal_on_one_circle_refutes(tmp_path):
    rows = []
    for case, b in (("1.5", 1.0), ("2.5", 1.0), ("3.5", 1.95)):   # R 3.5: 19.5 vs 20 mm
        rows += _rows("curvature", case, {**BASE, "C1": b, "C2": b, "C3": b},
                      jitter=("C1", "C2", "C3"))
    _write(tmp_path, "curvature", rows)
    # 0.5 mm against the 1 mm margin: equal on R 3.5, decided on the others
    v = _v3(tmp_path, "curvature_steady_state")
    assert v.verdict == Outcome.NOT_REPRODUCED
    ev = v.evidence
    assert ev.cases == ("1.5", "2.5", "3.5")
    assert [rd[0].outcome for rd in ev.per_case] == [
        "reproduced", "reproduced", "not reproduced"]
    assert ev.deciding.relation == Relation.EQUAL          # the circle that refutes it


# ----------------------------------------------------------------------- sizes


def _ratio_rows(factors):
    """C6 = factors × C3 member by member."""
    rows = _rows("curvature", "sum", {c: 2.0 for c in CTRLS if c != "C6"}, jitter=())
    c3 = _members(2.0, False)
    for i in range(N):
        for q in ("cost_true", "cost_believed"):
            rows.append(CostRow("curvature", "sum", "mce", "C6", str(i), q,
                                float(c3[i] * factors[i])))
    rows.append(CostRow("curvature", "sum", "mce", "C6", "noise_free", "cost_true",
                        float(np.mean(c3 * factors))))
    return rows


@pytest.mark.parametrize("factors, want, direction", [
    (np.full(N, 1.45), Outcome.REPRODUCED, "higher"),       # inside 1.45 ± 0.1
    (np.full(N, 0.96), Outcome.NOT_REPRODUCED, "lower"),    # reversed (today's 0.96)
    (np.full(N, 1.003), Outcome.NOT_REPRODUCED, "equal"),   # equal within the margin
    (np.full(N, 2.5), Outcome.PARTLY, "higher"),            # erratum v3.1: as claimed,
                                                            # the size disjoint
    (1.55 + 0.05 * (-1.0) ** np.arange(N), Outcome.UNDECIDED_HERE, "higher"),  # across 1.55
])
def test_ratio_band(tmp_path, factors, want, direction):
    _write(tmp_path, "curvature", _ratio_rows(factors))
    v = _v3(tmp_path, "curvature_c6_vs_c3")
    assert v.verdict == want
    assert v.record["effect"] == pytest.approx(np.mean(factors))
    assert v.record["band"] == [[pytest.approx(1.35), pytest.approx(1.55)]]
    assert v.record["direction"] == direction and v.record["pair"] == ["C6", "C3"]


def _improvement_rows(exp, case, ratio):
    """C1 (best interpolation) = ratio × C4 (best comparison), member by member."""
    means = {"C2": 3.0, "C3": 3.0, "C4": 2.0, "C5": 2.5, "C6": 2.5}
    rows = _rows(exp, case, means, jitter=())
    c4 = _members(2.0, False)
    for i in range(N):
        for q in ("cost_true", "cost_believed"):
            rows.append(CostRow(exp, case, "mce", "C1", str(i), q, float(c4[i] * ratio[i])))
    rows.append(CostRow(exp, case, "mce", "C1", "noise_free", "cost_true",
                        float(np.mean(c4 * ratio))))
    return rows


@pytest.mark.parametrize("imp_sin, imp_circ, want", [
    (0.20, 0.0, Outcome.REPRODUCED),       # inside 15–25 % on one experiment: "up to"
    (0.009, 0.0, Outcome.PARTLY),          # 1.8 % lower cost: decided, the size far off
    (0.0045, 0.0, Outcome.NOT_REPRODUCED),  # 0.9 % lower cost: equal within the margin
    (None, 0.0, Outcome.UNDECIDED_HERE),   # sinusoid's interval across the 15 % edge
])
def test_improvement_band(tmp_path, imp_sin, imp_circ, want):
    if imp_sin is None:
        per = 0.15 + 0.03 * (-1.0) ** np.arange(N)
        r_sin = (1 - per) ** 2
    else:
        r_sin = np.full(N, (1 - imp_sin) ** 2)
    _write(tmp_path, "sinusoid", _improvement_rows("sinusoid", "all", r_sin))
    _write(tmp_path, "curvature", _improvement_rows("curvature", "sum",
                                                    np.full(N, (1 - imp_circ) ** 2 - 1e-9)))
    v = _v3(tmp_path, "improvement_20")
    assert v.verdict == want
    assert v.record["band"] == [[pytest.approx(0.15), pytest.approx(0.25)]]


def test_improvement_misfiled_in_v2_as_a_tie(tmp_path):
    """Regression: 'errors improved up to 20 %' measured at 0.47 % of RMS error (0.9 % of
    cost, below the 1 % that counts) and 0 % is refuted by v3, where v2 filed it
    'indistinguishable here'."""
    _write(tmp_path, "sinusoid", _improvement_rows("sinusoid", "all",
                                                   np.full(N, (1 - 0.0047) ** 2)))
    _write(tmp_path, "curvature", _improvement_rows("curvature", "sum", np.full(N, 1.0)))
    v = _v3(tmp_path, "improvement_20")
    assert v.verdict == Outcome.NOT_REPRODUCED
    sin = v.evidence.parts[0]
    assert (sin.experiment, sin.a, sin.b) == ("sinusoid", "C1", "C4")
    assert sin.value == pytest.approx(0.0047) and sin.direction.relation == Relation.EQUAL


# ------------------------------------------------------------------------- MCE


def _mce_csv(tmp_path, costs):
    rows = [[c, i, 1.0 + i, 2.0, 3.0, "", "", float(v)] for c, vals in costs.items()
            for i, v in enumerate(vals)]
    store.write_table(tmp_path / "mce_paper.csv",
                      ["controller", "trial", "kx", "ky", "kpsi", "kp", "ka", "cost"], rows,
                      {"tf": TF}, 1)


@pytest.mark.parametrize("f1, f2, want", [
    (1.2, 1.1, Outcome.REPRODUCED), (0.8, 1.1, Outcome.NOT_REPRODUCED),
    (1.0, 1.1, Outcome.NOT_REPRODUCED), (1.0 + 1e-4, 1.1, Outcome.NOT_REPRODUCED)])
def test_mce_paired(tmp_path, f1, f2, want):
    base = np.linspace(2.0, 10.0, 50)
    _mce_csv(tmp_path, {"C1": base * f1, "C2": base * f2, "C3": base})
    assert _v3(tmp_path, "mce_c3_below").verdict == want


def _seeds_csv(tmp_path, minima):
    rows = [[c, s, float(v)] for c, vals in minima.items() for s, v in enumerate(vals)]
    store.write_table(tmp_path / "mce_repeatability.csv", ["controller", "seed", "min_cost"],
                      rows, {"tf": TF, "n_trials": 1000}, 1)


def test_mce_ordering_misfiled_in_v2_as_a_tie(tmp_path):
    """Regression: minima within ±0.14 % of each other (the paper: C3 58 % below C1) are
    equal under v3 — the ordering is refuted; v2 filed it 'indistinguishable here'."""
    s = 2.31 + 0.001 * np.sin(np.arange(10))
    _seeds_csv(tmp_path, {"C3": s * 1.0005, "C2": s * 1.0002, "C1": s})
    v = _v3(tmp_path, "mce_ordering")
    assert v.verdict == Outcome.NOT_REPRODUCED
    assert [c.relation for c in v.comparisons] == [Relation.EQUAL, Relation.EQUAL]


@pytest.mark.parametrize("f3, f2, want", [
    (0.42, 0.72, Outcome.REPRODUCED), (1.2, 1.1, Outcome.NOT_REPRODUCED)])
def test_seed_ordering_known_answers(tmp_path, f3, f2, want):
    s = 2.31 + 0.01 * np.sin(np.arange(10))
    _seeds_csv(tmp_path, {"C3": s * f3, "C2": s * f2, "C1": s})
    assert _v3(tmp_path, "mce_ordering").verdict == want


@pytest.mark.parametrize("n_under, want", [(95, Outcome.REPRODUCED), (60, Outcome.PARTLY),
                                           (40, Outcome.NOT_REPRODUCED)])
def test_fraction_below_minimum_thresholds(tmp_path, n_under, want):
    """0.95, 0.6 and 0.4 of C2's trials under C1's minimum against the 90 % / 50 %
    thresholds (halving 'reproduced_at' would move the 60 % case)."""
    c1 = np.full(100, 2.0)
    c2 = np.where(np.arange(100) < n_under, 1.5, 2.5)
    _mce_csv(tmp_path, {"C1": c1, "C2": c2, "C3": c1})
    assert _v3(tmp_path, "c2_under_c1_min").verdict == want


def test_table1_minima_and_gains(tmp_path):
    best = {"C1": {"cost": 0.173}, "C2": {"cost": 0.124 * 1.1}, "C3": {"cost": 0.072}}
    store.write_result_json(tmp_path / "mce_best.json", best, {}, 1)
    assert _v3(tmp_path, "table1_minima").verdict == Outcome.REPRODUCED
    best = {"C1": {"cost": 2.0}, "C2": {"cost": 2.0 * 0.124 / 0.173}, "C3": {"cost": 0.83}}
    store.write_result_json(tmp_path / "mce_best.json", best, {}, 1)
    assert _v3(tmp_path, "table1_minima").verdict == Outcome.PARTLY
    comp = [{"controller": c, "cost": 2.0, "table1_gains_cost": 2.05} for c in
            ("C1", "C2", "C3")]
    store.write_result_json(tmp_path / "mce_paper_summary.json",
                            {"table1_comparison": comp}, {}, 1)
    store.write_result_json(tmp_path / "mce_repeatability_summary.json",
                            {c: {"gains": {"kx": {"q05": 0.1, "q95": 4.0}}}
                             for c in ("C1", "C2", "C3")}, {}, 1)
    assert _v3(tmp_path, "table1_gains").verdict == Outcome.REPRODUCED
    comp[1]["table1_gains_cost"] = 40.0
    store.write_result_json(tmp_path / "mce_paper_summary.json",
                            {"table1_comparison": comp}, {}, 1)
    assert _v3(tmp_path, "table1_gains").verdict == Outcome.NOT_REPRODUCED


# ------------------------------------------------------------- the rest, unchanged


def test_oscillation_and_section3_kinds(tmp_path):
    calm = {"effort_at_limit": 0.0, "effort_tv_r": 0.03, "effort_r2": 0.1, "effort_tv_u": 0.01}
    _write(tmp_path, "sinusoid", _rows("sinusoid", "all", BASE,
                                       extra={c: calm for c in CTRLS}))
    assert _v3(tmp_path, "sinusoid_no_oscillation").verdict == Outcome.REPRODUCED
    assert _v3(tmp_path, "sample_size").verdict == Outcome.NOT_REPRODUCED   # eq. 20: 656
    runs = [{"controller": c, "final_ratio": 1e-6, "rate": 1.0, "r2": 0.99, "x0": [0, 0, 0]}
            for c in ("C1", "C2", "C3")]
    store.write_result_json(tmp_path / "convergence_exponential.json", {"runs": runs}, {}, 1)
    assert _v3(tmp_path, "exponential_convergence").verdict == Outcome.REPRODUCED
    runs[0]["r2"] = 0.5
    store.write_result_json(tmp_path / "convergence_exponential.json", {"runs": runs}, {}, 1)
    assert _v3(tmp_path, "exponential_convergence").verdict == Outcome.PARTLY
    conv = {"line": {c: {"perturbation_order": i + 1.0} for i, c in
                     enumerate(("C1", "C2", "C3"))}}
    store.write_result_json(tmp_path / "convergence.json", conv, {}, 1)
    _write(tmp_path, "curvature", [r for case in ("1.5", "2.5", "3.5")
                                   for r in _rows("curvature", case, BASE)])
    # A holds (slopes 1, 2, 3), B fails (every tube entry 3.0 s): partly
    assert _v3(tmp_path, "convergence_order").verdict == Outcome.PARTLY


def test_every_kind_has_a_class_and_every_v3_claim_an_instance():
    from wmrcore.claims.evidence import EVIDENCE
    from wmrcore.claims.kinds import KINDS
    assert {c.kind for c in V3.criteria} == set(KINDS) == set(EVIDENCE)
    assert all(type(c) is KINDS[c.kind] for c in V3.criteria)
    reg = json.loads(json.dumps(V3.section))
    assert "REVISED AFTER THE V2 VERDICTS WERE SEEN" in reg["written"]
    (e,) = reg["errata"]
    assert e["label"] == "REVISED AFTER RESULTS WERE SEEN" and e["declared"] == "2026-12-21"
    assert set(e["applies_to"]) == {"ratio_band", "improvement_band"}
