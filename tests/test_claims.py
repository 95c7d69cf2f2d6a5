"""Claims registry and verdict logic (wmrcore.claims), on fixtures in tmp_path only."""

from __future__ import annotations

import pytest

from wmrcore import claims, store

ALL = ("C1", "C2", "C3", "C4", "C5", "C6")


def _entry(cost, point=None):
    return {"cost": cost, "cost_estimate": cost, "cost_control_point": point}


def _write(folder, name, obj):
    store.write_result_json(folder / name, obj, {"fixture": True}, 0)


def _fixtures(folder, sin=None, curv=None):
    """A consistent fake results folder (every input file of every claim)."""
    best = {"C1": {"cost": 0.18, "gains": {"kx": 1.0, "ky": 1.0, "kpsi": 2.0}},
            "C2": {"cost": 0.125, "gains": {"kx": 1.2, "ky": 1.0, "kpsi": 2.1}},
            "C3": {"cost": 0.07, "gains": {"kx": 1.1, "ky": 1.1, "kpsi": 1.9}}}
    _write(folder, "mce_best.json", best)
    rows = [("C1", i, 0.2 + 0.01 * i) for i in range(10)]
    rows += [("C2", i, 0.1 + 0.001 * i) for i in range(9)] + [("C2", 9, 5.0)]
    store.write_table(folder / "mce_paper.csv", ["controller", "trial", "cost"], rows, {}, 0)
    rep = [("C1", s, 0.3) for s in range(10)] + [("C2", s, 0.2) for s in range(10)]
    rep += [("C3", s, 0.1 if s < 9 else 0.25) for s in range(10)]
    store.write_table(folder / "mce_repeatability.csv", ["controller", "seed", "min_cost"],
                      rep, {}, 0)
    sin = sin or {c: _entry(v) for c, v in zip(ALL, (3, 2, 1, 4, 5, 6), strict=True)}
    _write(folder, "sinusoid_costs.json", {"gainsets": {"mce": sin}})
    if curv is None:
        curv = {c: {k: _entry(v) for k in ("1.5", "2.5", "3.5", "sum")}
                for c, v in zip(ALL, (3.0, 2.0, 1.0, 1.4, 9.0, 1.45), strict=True)}
        curv["C4"] = {k: _entry(1.4, 1.2) for k in ("1.5", "2.5", "3.5", "sum")}
    _write(folder, "curvature_costs.json", {"gainsets": {"mce": curv}})
    runs = [{"controller": c, "x0": [0, 0, 0], "rate": 1.0, "r2": 0.999, "final_ratio": 1e-9}
            for c in ("C1", "C2", "C3")]
    _write(folder, "convergence_exponential.json", {"runs": runs})


def _by_id(verdicts):
    return {v.id: v for v in verdicts}


def test_registry_loads_and_every_claim_has_a_criterion():
    reg = claims.load_claims()
    ids = [c["id"] for c in reg["claims"]]
    for need in ("table1_minima", "table1_gains", "c2_under_c1_min", "mce_ordering",
                 "sinusoid_c3_lowest", "curvature_c3_lowest", "curvature_c4_vs_c3_a",
                 "curvature_c4_vs_c3_b", "curvature_c6_vs_c3", "curvature_c5_worst",
                 "improvement_20", "sample_size", "exponential_convergence"):
        assert need in ids
    md = claims.criteria_markdown(reg)
    from wmrcore.claims.typeset import typeset
    for c in reg["claims"]:                 # the text as the book prints it (CΦ, ±, √)
        assert typeset(c["criterion"]["text"]) in md


def test_registry_agrees_with_table1_json():
    from wmrcore import paths

    t1 = paths.PAPER_DATA / "table1.json"
    if not t1.exists():
        pytest.skip("data/paper/table1.json not present")
    table = store.read_json(t1)["controllers"]
    reg = {c["id"]: c for c in claims.load_claims()["claims"]}
    for k, v in reg["table1_minima"]["paper_values"].items():
        assert table[k]["cost"] == v
    for k, g in reg["table1_gains"]["paper_values"].items():
        assert table[k]["gains"] == g


def test_sample_size_theorem1():
    # eq. 20: ln(100)/ln(1/0.993) = 655.6 -> 656, not the paper's 1,000
    assert claims.sample_size(0.01, 0.007) == 656
    # the boundary delta = (1 - eps)^N in both directions is tested in tests/test_paper.py
    with pytest.raises(ValueError):
        claims.sample_size(0.0, 0.1)


def test_v1_is_a_frozen_dated_record_of_its_committed_verdicts():
    reg = claims.load_claims()
    rec = claims.frozen_record("v1", reg)
    assert rec["frozen"] == "2026-12-18" and "2026-12-16" in rec["computed"]
    vs = claims.v1_verdicts(reg)
    assert [v.id for v in vs] == [c["id"] for c in reg["claims"]]
    assert all(v.verdict in claims.VERDICTS for v in vs)
    by = {v.id: v.verdict for v in vs}
    # the v1 verdicts as committed (the last claims_v1.json): 1 / 3 / 9
    assert by["exponential_convergence"] == "reproduced"
    assert [by[i] for i in ("curvature_c4_vs_c3_a", "curvature_c4_vs_c3_b",
                            "improvement_20")] == ["partly"] * 3
    assert sum(v == "not reproduced" for v in by.values()) == 9


def test_v2_is_a_frozen_dated_record_and_renders():
    """v2 is no longer evaluated: its verdicts and its sensitivity are the record of the
    last run that computed them (claims_v2.json at e138261), and they render."""
    from wmrcore.claims import page

    reg = claims.load_claims()
    rec = claims.frozen_record("v2", reg)
    assert rec["frozen"] == "2026-12-21" and "e138261" in rec["computed"]
    vs = claims.v2_verdicts(reg)
    assert [v.id for v in vs] == [c["id"] for c in reg["criteria_v2"]["claims"]]
    by = {v.id: str(v.verdict) for v in vs}
    # the v2 verdicts as last computed: 2 reproduced, 2 partly, 12 not, 2 ties
    assert [sum(w == k for w in by.values()) for k in (
        "reproduced", "partly", "not reproduced", "indistinguishable here")] == [2, 2, 12, 2]
    assert by["mce_ordering"] == by["improvement_20"] == "indistinguishable here"
    assert by["curvature_c4_vs_c3"] == "partly"
    assert all(v.evidence is None and v.reason for v in vs)
    sens = claims.v2_sensitivity(reg)
    table = page.sensitivity_markdown(sens, vs, "v2, frozen record")
    assert table.count("\n|") >= len(vs) + 1 and "criteria v2, frozen record" in table
    crit = page.criteria_version_markdown(reg["criteria_v2"])
    assert "**Tie rule**" in crit and reg["criteria_v2"]["tie_rule"]["text"] in crit
    with pytest.raises(ValueError, match="frozen records"):
        claims.load_version("v2")


def test_frozen_records_are_checked():
    reg = claims.load_claims()
    bad = {**reg, "v1_record": {**reg["v1_record"], "verdicts": [
        {**reg["v1_record"]["verdicts"][0], "verdict": "indistinguishable here"}]}}
    with pytest.raises(ValueError, match="not one of reproduced"):
        claims.v1_verdicts(bad)
    with pytest.raises(ValueError, match="v1_record"):
        claims.v1_verdicts({k: v for k, v in reg.items() if k != "v1_record"})
    bad2 = {**reg, "v2_record": {**reg["v2_record"], "verdicts": [
        {**reg["v2_record"]["verdicts"][0], "id": "no_such_claim"}]}}
    with pytest.raises(ValueError, match="names no v2 claim"):
        claims.v2_verdicts(bad2)
    with pytest.raises(ValueError, match="frozen version"):
        claims.frozen_verdicts("v3")


def test_missing_input_raises_naming_the_file_or_is_pending(tmp_path):
    v3 = claims.load_version("v3")
    with pytest.raises(claims.MissingInput, match="mce_best.json") as exc:
        v3.evaluate(tmp_path)
    assert exc.value.names == ("mce_best.json",)
    vs = {v.id: v for v in v3.evaluate(tmp_path, on_missing="pending")}
    assert vs["curvature_c5_worst"].verdict == "pending"
    assert vs["curvature_c5_worst"].reason == (
        "input file experiment_costs_curvature.csv of the verdict is missing")
    assert str(tmp_path) not in vs["curvature_c5_worst"].reason   # no machine path
    # a malformed file is an error, not pending
    store.write_result_json(tmp_path / "mce_best.json", {"C1": {"cost": 1.0}}, {}, 0)
    with pytest.raises(ValueError, match="lacks controller"):
        v3.evaluate(tmp_path, on_missing="pending")
    assert vs["sample_size"].verdict == "not reproduced"     # needs no input
    with pytest.raises(ValueError, match="on_missing"):
        v3.evaluate(tmp_path, on_missing="ignore")


def test_untrusted_input_is_refused_and_several_folders_first_wins(tmp_path):
    a, b = tmp_path / "a", tmp_path / "b"
    a.mkdir()
    b.mkdir()
    good = [{"controller": c, "x0": [0, 0, 0], "rate": 1.0, "r2": 0.999, "final_ratio": 1e-9}
            for c in ("C1", "C2", "C3")]
    _write(b, "convergence_exponential.json", {"runs": good})
    _write(a, "convergence_exponential.json", {"runs": [{**good[0], "r2": 0.5}]})
    crit = claims.load_version("v3").by_id("exponential_convergence")
    rule = claims.live_rule()
    assert crit.evaluate([b], rule).verdict == "reproduced"
    assert crit.evaluate([a, b], rule).verdict == "partly"   # a's file: not log-linear
    (a / "convergence_exponential.json.provenance.json").unlink()
    with pytest.raises(ValueError, match="provenance"):
        crit.evaluate([a, b], rule)


def test_rendering():
    vs = claims.v1_verdicts()
    table = claims.table_markdown(vs)
    assert table.count("\n") == len(vs) + 2
    head = [h.strip() for h in table.splitlines()[0].strip("|").split("|")]
    assert head == ["Claim", "Where", "Paper", "Ours", "v1 verdict", "Reason"]
    summary = claims.summary_markdown(vs)
    assert summary.startswith(f"Of the paper's {len(vs)} checked claims")
    oq = claims.open_quantities_markdown()
    for word in ("amplitude", "root", "ψ̇ez", "C2 speed normalisation", "fuzzy", "Plants",
                 "Odometry noise"):
        assert word in oq


# ------------------------------------------------- a user's controller beside C1–C6
def _entries(**costs):
    return {c: {"cost": v, "cost_mean": 2 * v} for c, v in costs.items()}


def test_comparison_rows_rank_ratio_and_whether_c3_stays_lowest():
    sin = _entries(C1=3.0, C2=2.0, C3=1.0, C4=4.0, C5=5.0, C6=6.0, Mine=0.5)
    curv = {c: {"1.5": e, "sum": e} for c, e in _entries(C1=3.0, C3=1.0, C4=0.9,
                                                         Mine=2.0).items()}
    rows = claims.controller_comparison("Mine", mce={"C1": 2.5, "C3": 2.0, "Mine": 2.2},
                                        sinusoid=sin, curvature=curv,
                                        durations={"mce": 60.0})
    mce_row, s, c = rows
    assert (mce_row["rank"], mce_row["n"], mce_row["claim_survives"]) == (2, 3, "reproduced")
    assert mce_row["ratio_to_C3"] == pytest.approx(1.1) and mce_row["floor"]
    # cost_mean by default (2 x cost here): the ratio is unchanged, the costs are doubled
    assert (s["cost"], s["cost_C3"], s["rank"], s["n"]) == (1.0, 2.0, 1, 7)
    assert s["vs_C3"] == "lower" and not s["floor"]
    assert (s["claim_holds_without"], s["claim_survives"]) == ("reproduced", "not reproduced")
    assert s["best_interpolation"] == ["C3", 2.0] and s["best_comparison"] == ["C4", 8.0]
    # curvature: C4 10 % below C3, so the claim fails whatever the guest does
    assert (c["rank"], c["claim_survives"], c["vs_C3"]) == (3, "not reproduced", "higher")
    assert c["claim_holds_without"] == "not reproduced"
    assert c["best_comparison"] == ["C4", 1.8]
    md = claims.comparison_markdown(rows, "Mine")
    assert md.count("\n") == 5 and "1 of 7" in md and "not reproduced" in md


def test_comparison_judges_c3_lowest_by_the_interval_rule():
    """Costs 0.5 % apart are equal under the margin of 1 %: 'C3 lowest' is refuted, not
    held up by a ranking of the means; 2 % apart it holds.  With the integration time
    the 1 mm floor enters the margin: at a cost of 0.01 over 60 s it is the larger part."""
    near = {"C1": 1.005, "C3": 1.0, "Mine": 1.5}
    (row,) = claims.controller_comparison("Mine", sinusoid=near)
    assert row["claim_holds_without"] == "not reproduced" and row["rank"] == 3
    (row,) = claims.controller_comparison("Mine", sinusoid={**near, "C1": 1.02})
    assert row["claim_holds_without"] == row["claim_survives"] == "reproduced"
    small = {"C1": 0.0103, "C3": 0.01, "Mine": 0.02}          # 3 % apart, RMS 0.3 mm
    (row,) = claims.controller_comparison("Mine", sinusoid=small)
    assert row["claim_holds_without"] == "reproduced"
    (row,) = claims.controller_comparison("Mine", sinusoid=small,
                                          durations={"sinusoid": 60.0})
    assert row["claim_holds_without"] == "not reproduced"     # below the 1 mm floor


def test_comparison_falls_back_to_cost_without_odometry_and_refuses_gaps():
    plain = {"C3": {"cost": 1.0}, "Mine": {"cost": 1.5}}
    (row,) = claims.controller_comparison("Mine", sinusoid=plain)
    assert row["ratio_to_C3"] == pytest.approx(1.5) and row["best_comparison"] is None
    assert row["claim_holds_without"] is None and row["claim_survives"] == "reproduced"
    with pytest.raises(ValueError, match="at least one"):
        claims.controller_comparison("Mine")
    with pytest.raises(ValueError, match="'Mine'"):
        claims.controller_comparison("Mine", mce={"C3": 1.0})
    with pytest.raises(ValueError, match="'C3'"):
        claims.controller_comparison("Mine", sinusoid={"Mine": {"cost": 1.0},
                                                       "C3": {"cost": float("nan")}})
