"""The explanation study "Why C3 does not win" (wmrcore.studies.why_c3*): its declaration,
its rule on hand-made comparisons, the time split and the limit detector against closed
forms and the plant itself, and the committed full-size study against the experiments'
own cost tables, the declaration and the generated paragraph."""

from __future__ import annotations

import json
import math
import re
import shutil
import subprocess

import numpy as np
import pytest

from wmrcore import paper, paths, store
from wmrcore.cost import tracking_cost
from wmrcore.experiments.costs import cost_file, read_cost_table
from wmrcore.outcome import IntervalRule, Relation
from wmrcore.pipeline.params import load_params
from wmrcore.plants import parameters
from wmrcore.plants.mobilesim import MobileSimPlant
from wmrcore.reporting import stable
from wmrcore.studies import retuned_gains, why_c3_study
from wmrcore.studies import why_c3_report as report
from wmrcore.studies.why_c3_accrual import (
    binding,
    cumulative_difference,
    integrand,
    limit_intervals,
    split,
)
from wmrcore.studies.why_c3_rule import Status, answer, compare_pair, explain, v3_rule
from wmrcore.studies.why_c3_runs import GRID_CELL, experiment_cases, variants

FULL = paths.RESULTS / "full" / "study_why_c3" / "data" / "study_why_c3.json"
FULL_YAML = paths.REPO_ROOT / "notebooks" / "params" / "study_why_c3.full.yaml"


def _full():
    if not FULL.is_file():
        pytest.skip("the full-size study is not committed")
    return store.read_result_json(FULL)


# ------------------------------------------------------------------ the declaration

def test_the_declaration_names_a_baseline_for_every_counterfactual():
    d = paper.why_c3_declaration()
    ids = {"primary"} | {c["id"] for c in d["counterfactuals"]}
    assert all(c["against"] in ids and c["against"] != c["id"] for c in d["counterfactuals"])
    # every factor of the issue has at least one counterfactual
    assert {c["factor"] for c in d["counterfactuals"]} == set(d["factors"]) == {
        "gains", "plant", "limits", "start", "sensing"}
    assert d["quantity"]["pairs"] == [["C3", "C1"], ["C2", "C1"], ["C3", "C6"]]
    # a deterministic plant is set against a deterministic run (only the plant differs)
    det = {c["id"] for c in d["counterfactuals"] if not c["odometry"]}
    for c in d["counterfactuals"]:
        if c["plant"] in ("kinematic", "mobilesim"):
            assert c["against"] in det


def test_a_malformed_declaration_is_refused_naming_what_is_wrong(tmp_path):
    d = paper.why_c3_declaration()
    bad = dict(d)
    del bad["rule"]
    p = tmp_path / "d.json"
    p.write_text(json.dumps(bad))
    with pytest.raises(ValueError, match="'rule'"):
        paper.why_c3_declaration(p)
    twice = dict(d, counterfactuals=d["counterfactuals"] + d["counterfactuals"][:1])
    p.write_text(json.dumps(twice))
    with pytest.raises(ValueError, match="declared twice"):
        paper.why_c3_declaration(p)
    lost = dict(d, counterfactuals=[dict(d["counterfactuals"][0], against="nowhere")])
    p.write_text(json.dumps(lost))
    with pytest.raises(ValueError, match="unknown run 'nowhere'"):
        paper.why_c3_declaration(p)


def test_the_rule_is_criteria_v3s_interval_rule_with_its_settings():
    raw = json.loads((paths.PAPER_DATA / "claims.json").read_text(encoding="utf-8"))
    t = raw["criteria_v3"]["interval_rule"]
    r = v3_rule()
    assert isinstance(r, IntervalRule)
    assert (r.rel_min, r.floor_rms, r.level) == (t["rel_min"], t["floor_rms"], t["level"])


def test_variants_resolve_the_lifted_limits_to_numbers():
    vs = {v.id: v for v in variants()}
    lim = parameters.limits()
    k = paper.why_c3_declaration()["settings"]["lifted_speed_factor"]
    assert vs["speed_lifted"].options == {"max_speed": k * lim["max_speed"],
                                          "max_turn_rate": k * lim["max_turn_rate"]}
    assert vs["rot_accel_lifted"].options == {"rot_accel": math.inf, "rot_decel": math.inf}
    assert vs["primary"].plant_options() == {"odometry": True, "ekf": False}
    assert vs["odometry_off"].plant_options() == {}
    # runs that differ only in gains or start share one batch; a lifted speed does not
    assert vs["primary"].group() == vs["gains_pioneer"].group() == vs["start_aligned"].group()
    assert vs["speed_lifted"].group() != vs["primary"].group()
    assert vs["plant_mobilesim"].group() == vs["rot_accel_lifted"].group()
    assert "plant_mujoco" not in {v.id for v in variants(["pioneer", "mobilesim"])}


# ------------------------------------------------------------------ the rule

def test_identical_controllers_are_equal_with_an_interval_and_in_one_run():
    x = np.array([1.2, 1.25, 1.19, 1.3])
    c = compare_pair(x, x.copy(), "C3", "C1", duration=60.0)
    assert c.relation == Relation.EQUAL and c.ci == (0.0, 0.0) and c.diff == 0.0
    one = compare_pair([1.2], [1.2], "C3", "C1", duration=60.0)
    assert one.relation == Relation.EQUAL and one.ci is None


def _c(relation, diff):
    return {"relation": relation, "diff": diff}


def test_explain_applies_the_declared_rule_to_each_counterfactual():
    comps = {"base": _c("higher", 0.16), "eq": _c("equal", 0.001), "lo": _c("lower", -0.05),
             "und": _c("undecided", 0.01), "hi": _c("higher", 0.6),
             "base2": _c("equal", 0.003), "on2": _c("higher", 0.2)}
    against = {"eq": "base", "lo": "base", "und": "base", "hi": "base", "on2": "base2",
               "absent": "base"}
    st = explain(comps, against)
    assert {k: v["status"] for k, v in st.items()} == {
        "eq": Status.EXPLAINS, "lo": Status.EXPLAINS, "und": Status.UNDECIDED,
        "hi": Status.DOES_NOT_EXPLAIN, "on2": Status.NO_PENALTY}
    assert st["lo"]["change"] == pytest.approx(-0.21)
    with pytest.raises(ValueError, match="no comparison"):
        explain({"x": _c("equal", 0.0)}, {"x": "missing"})


def test_answer_reports_one_several_none_and_no_penalty():
    st = explain({"b": _c("higher", 0.2), "x": _c("equal", 0.0), "y": _c("higher", 0.1),
                  "z": _c("higher", 0.3)}, {"x": "b", "y": "b", "z": "b"})
    assert answer(st, ["x", "y", "z"]) == {"kind": "one", "factors": ["x"], "undecided": [],
                                           "largest_drop": None}
    st2 = explain({"b": _c("higher", 0.2), "x": _c("equal", 0.0), "y": _c("lower", -0.1)},
                  {"x": "b", "y": "b"})
    assert answer(st2, ["y", "x"])["factors"] == ["y", "x"]
    assert answer(st2)["kind"] == "several"
    st3 = explain({"b": _c("higher", 0.2), "y": _c("higher", 0.1), "z": _c("undecided", 0.15),
                   "w": _c("higher", 0.3)}, {"y": "b", "z": "b", "w": "b"})
    a3 = answer(st3, ["w", "y", "z"])
    assert (a3["kind"], a3["factors"], a3["undecided"], a3["largest_drop"]) == (
        "none", [], ["z"], "y")
    st4 = explain({"b": _c("equal", 0.0), "x": _c("higher", 0.1)}, {"x": "b"})
    assert answer(st4)["kind"] == "no penalty"


# ------------------------------------------------------------------ time split, limits

def test_the_cumulative_difference_is_the_trapezoid_integral_and_ends_at_the_cost_gap():
    T = 0.1
    t = np.arange(601) * T
    ga = np.stack([t ** 2, 2 * t ** 2], axis=1)
    D = cumulative_difference(ga, np.zeros_like(ga), T)
    # trapezoid rule of t²: t³/3 + T² t / 6 exactly
    want = t ** 3 / 3 + T ** 2 * t / 6
    assert np.allclose(D[:, 0], want, rtol=1e-12, atol=1e-12)
    assert np.allclose(D[:, 1], 2 * want, rtol=1e-12, atol=1e-12)
    # on tracking errors: D(t_f) is the difference of eq. 23's costs (wmrcore.cost)
    rng = np.random.default_rng(3)
    ex_a, ey_a, ex_b, ey_b = rng.normal(size=(4, 601, 5))
    pose_a = np.stack([-ex_a, -ey_a, np.zeros_like(ex_a)], axis=2)
    pose_b = np.stack([-ex_b, -ey_b, np.zeros_like(ex_b)], axis=2)
    zero = np.zeros(601)
    Dc = cumulative_difference(integrand(zero, zero, pose_a), integrand(zero, zero, pose_b), T)
    gap = tracking_cost(ex_a, ey_a, T) - tracking_cost(ex_b, ey_b, T)
    assert np.allclose(Dc[-1], gap, rtol=1e-12, atol=1e-13)


def test_the_split_before_and_after_t_s_sums_to_the_total_pair_by_pair():
    T = 0.1
    t = np.arange(601) * T
    rng = np.random.default_rng(5)
    D = np.cumsum(rng.normal(size=(601, 6)), axis=0)
    D[0] = 0.0
    s = split(t, D, 20.0, 0.95)
    assert s["before"]["mean"] == pytest.approx(np.mean(D[200]), abs=1e-12)
    assert s["before"]["mean"] + s["after"]["mean"] == pytest.approx(s["total"]["mean"],
                                                                     abs=1e-12)
    assert s["share_before"] + s["share_after"] == pytest.approx(1.0, abs=1e-12)
    lo, hi = s["total"]["ci"]
    assert lo < s["total"]["mean"] < hi
    with pytest.raises(ValueError, match="t_s"):
        split(t, D, 61.0, 0.95)


def test_limit_intervals_of_a_hand_made_mask():
    t = np.arange(7) * 0.1
    assert limit_intervals(t, [False, True, True, False, True, False]) == [
        [0.1, pytest.approx(0.3)], [pytest.approx(0.4), pytest.approx(0.5)]]
    assert limit_intervals(t, [False] * 6) == []
    assert limit_intervals(t, [True] * 6) == [[0.0, pytest.approx(0.6)]]
    with pytest.raises(ValueError, match="one flag per cycle"):
        limit_intervals(t, [True] * 7)


def test_binding_speed_at_the_limit_and_the_ramp_from_rest():
    lim = parameters.limits()
    K = 40
    cmd = np.zeros((K, 2))
    cmd[:, 0] = 1.0                         # above the 0.7 m/s limit
    b = binding(cmd, lim, 0.1)
    assert b["speed"].all() and not b["rotation"].any()
    # the ramp reaches 0.7 m/s at 0.3 m/s²: (k+1)·0.03 < 0.7 for k ≤ 22, then reached
    n_up = math.ceil(lim["max_speed"] / (lim["trans_accel"] * 0.1)) - 1
    assert b["acceleration"].tolist() == [True] * n_up + [False] * (K - n_up)
    # the same cycles as the MobileSim-like plant itself: its velocity short of the command
    p = MobileSimPlant()
    p.reset(np.zeros((1, 3)), 0.1)
    short = []
    rng = np.random.default_rng(2)
    cmd = np.stack([rng.uniform(-1, 1, K), rng.uniform(-3, 3, K)], axis=1)
    for u, r in cmd:
        p.step(np.array([u]), np.array([r]))
        sat = np.clip([u, r], [-lim["max_speed"], -lim["max_turn_rate"]],
                      [lim["max_speed"], lim["max_turn_rate"]])
        short.append(bool(np.any(np.abs(p.state_velocity[0] - sat) > 1e-12)))
    assert binding(cmd, lim, 0.1)["acceleration"].tolist() == short
    assert binding(cmd, lim, 0.1)["rotation"].tolist() == (np.abs(cmd[:, 1])
                                                           >= lim["max_turn_rate"]).tolist()


# ------------------------------------------------------------------ inputs and bad input

def test_bad_parameters_are_refused_before_any_run():
    g = {"mce": {}, "mce_grid_pioneer": {}}
    with pytest.raises(ValueError, match="ensemble"):
        why_c3_study(g, ensemble=1)
    with pytest.raises(ValueError, match="controllers must include C1 and C3"):
        why_c3_study(g, ensemble=2, controllers=["C1", "C2"])
    with pytest.raises(ValueError, match="plants must include 'pioneer'"):
        why_c3_study(g, ensemble=2, plants=["kinematic"])
    with pytest.raises(ValueError, match="radii"):
        experiment_cases("curvature", [2.0])
    with pytest.raises(ValueError, match=r"gains\['mce'\] lacks"):
        why_c3_study(g, ensemble=2, controllers=["C1", "C3"], plants=["pioneer"])
    with pytest.raises(ValueError, match="full-size grid"):
        retuned_gains({"cells": []})


def test_the_retuned_gains_come_from_the_same_mce_as_the_experiments_gains():
    """The grid reran the experiments' MCE: its MobileSim-like cell at the Section 5.1
    pose has mce_best.json's gains; its pioneer cell gives the re-tuned ones."""
    src = paths.full_size_reference("map_mce_grid.json")
    if src is None:
        pytest.skip("the full-size MCE grid is not committed")
    grid = store.read_result_json(src)
    best = store.read_result_json(paths.RESULTS / "mce_best.json")
    same = retuned_gains(grid, (GRID_CELL[0], "mobilesim"))
    assert {c: same[c] for c in best} == {c: best[c]["gains"] for c in best}
    pio = retuned_gains(grid)
    assert set(pio) == set(paper.CONTROLLERS) and pio["C3"] != best["C3"]["gains"]


@pytest.mark.slow
def test_a_small_study_pairs_the_experiments_own_members():
    """The baseline's members are the experiments' (run_sinusoid's ensemble), the circles'
    sum is member by member, and the cumulative split ends at the cost difference."""
    from wmrcore import experiments as ex

    mce, _ = ex.mce_gains(verbose=False)
    res = why_c3_study({"mce": mce, "mce_grid_pioneer": mce}, ensemble=2,
                       controllers=["C1", "C3"], plants=["pioneer"], radii=[1.5])
    runs = ex.run_sinusoid({"mce": {c: mce[c] for c in ("C1", "C3")}},
                           controllers=["C1", "C3"], ensemble=2,
                           plant_options={"odometry": True, "ekf": True})
    for c in ("C1", "C3"):
        assert res["costs"]["primary"]["all"][c]["cost"] == \
            runs.metrics["mce"][c]["members"]["cost_believed"]
    # the gains counterfactual with the primary's gains is the primary, pair by pair
    assert res["costs"]["gains_pioneer"] == res["costs"]["primary"]
    cmp = res["comparisons"]["sinusoid"]["C3-C1"]
    assert cmp["gains_pioneer"]["relation"] == cmp["primary"]["relation"]
    assert res["explanation"]["sinusoid"]["C3-C1"]["statuses"]["gains_pioneer"]["status"] in (
        str(Status.DOES_NOT_EXPLAIN), str(Status.NO_PENALTY))
    s = res["accrual"]["sinusoid"]["C3-C1"]["cases"]["all"]["split"]
    assert s["total"]["mean"] == pytest.approx(cmp["primary"]["diff"], rel=1e-10)
    circ = res["costs"]["primary"]
    assert circ["sum"]["C3"]["cost"] == [math.fsum([x]) for x in circ["1.5"]["C3"]["cost"]]


# ------------------------------------------------------------------ the committed study

def test_the_committed_study_is_the_declared_full_size():
    res = _full()
    full = load_params(FULL_YAML)
    p = res["params"]
    assert p["ensemble"] == full["ensemble"] == 20
    assert p["controllers"] == full["controllers"] and p["plants"] == full["plants"]
    assert [float(c) for c in p["circles"]] == full["radii"]
    decl = paper.why_c3_declaration()
    assert [v["id"] for v in res["variants"]] == ["primary"] + [
        c["id"] for c in decl["counterfactuals"]]
    assert p["declaration"]["written"] == decl["written"]
    # a lift that did not lift never touches the pair the answer is about, or it says so
    a, b = decl["quantity"]["primary_pair"]
    if any(h["controller"] in (a, b) for h in res["lifts"]):
        assert report.lifts_sentence(res) in report.answer_markdown(res)


def test_the_committed_baseline_is_the_experiments_cost_tables():
    """The primary run's members are the cost tables' ensemble rows, and its C3 − C1 is the
    comparison the verdict made (the same rule, the same pairs)."""
    res = _full()
    rule = v3_rule()
    for exp, case in (("sinusoid", "all"), ("curvature", "sum")):
        t = read_cost_table(paths.RESULTS / cost_file(exp))
        vals, _ = t.reading(exp, case, "believed")
        for c in res["params"]["controllers"]:      # two committed files: bit for bit
            assert np.array_equal(res["costs"]["primary"][case][c]["cost"], vals[c])
        want = rule.compare(vals["C3"], vals["C1"], a="C3", b="C1", scale="cost",
                            duration=t.duration(exp, case, "mce"))
        got = res["comparisons"][exp]["C3-C1"]["primary"]
        assert got["relation"] == str(want.relation)
        assert got["diff"] == pytest.approx(want.diff, rel=1e-10)
        assert got["ci"] == pytest.approx(list(want.ci), rel=1e-9)


def test_the_declaration_precedes_the_committed_full_study():
    """Every commit that wrote the declaration is an ancestor of the revision that computed
    the committed full-size study, and the declaration has not changed since."""
    git = shutil.which("git")
    if not FULL.is_file():
        pytest.skip("the full-size study is not committed")
    prov = store.read_json(FULL.with_name(FULL.name + ".provenance.json"))
    rev = str(prov.get("git_revision") or "")
    if not git or not rev:
        pytest.skip("no git or no revision in the provenance")
    assert not rev.endswith("+dirty"), "the full study was computed from a dirty tree"

    def run(*args):
        return subprocess.run([git, *args], cwd=paths.REPO_ROOT, capture_output=True,
                              text=True, check=False)

    if run("cat-file", "-e", f"{rev}^{{commit}}").returncode != 0:
        pytest.skip("the computing revision is not in this clone's history")
    log = run("log", "--format=%H", "--", "data/paper/why_c3.json")
    commits = log.stdout.split()
    if log.returncode != 0 or not commits:
        pytest.skip("the declaration's history is not available")
    for c in commits:
        if run("merge-base", "--is-ancestor", c, rev).returncode == 0:
            assert c != rev, "the declaration was written in the computing commit"
            continue
        pytest.fail(f"the declaration was changed in {c[:7]}, after the study was computed "
                    f"at {rev[:7]}")
    then = run("show", f"{rev}:data/paper/why_c3.json")
    assert then.stdout == (paths.PAPER_DATA / "why_c3.json").read_text(encoding="utf-8")


_NUMBER = re.compile(r"[+-]?\d+(?:\.\d+)?(?: × 10[⁻⁰¹²³⁴⁵⁶⁷⁸⁹]+)?")


def _stables(obj) -> set[str]:
    out: set[str] = set()

    def walk(o):
        if isinstance(o, bool):
            return
        if isinstance(o, (int, float)) and math.isfinite(o):
            for x in (o, 100 * o, 1000 * o):
                out.update({stable(x), stable(x, sign=True), stable(abs(x))})
            out.add(f"{o:g}")
        elif isinstance(o, dict):
            for v in o.values():
                walk(v)
        elif isinstance(o, list):
            for v in o:
                walk(v)
    walk(obj)
    return out


def test_the_answer_paragraphs_numbers_are_the_result_files():
    res = _full()
    text = report.answer_markdown(res)
    known = _stables(res) | {"20", "0"}
    found = [m.group(0) for m in _NUMBER.finditer(text)]
    assert found
    # every number of the paragraph is a number of the result file, as printed
    missing = [x for x in found if x not in known and x.lstrip("+-") not in known]
    assert not missing, missing
    base = res["comparisons"]["sinusoid"]["C3-C1"]["primary"]
    assert stable(base["diff"]) in text and f"{stable(100 * base['rel'], sign=True)} %" in text
    for f in res["explanation"]["sinusoid"]["C3-C1"]["answer"]["factors"]:
        assert next(v["label"] for v in res["variants"] if v["id"] == f) in text
    words = {str(r) for r in Relation}
    assert any(f": {w})" in text for w in words)


def test_the_reduced_run_says_its_size():
    res = _full()
    small = json.loads(json.dumps(res))
    small["params"].update(ensemble=4, circles=["1.5"])
    assert not report.is_reduced(res) and report.is_reduced(small)
    assert "4 odometry-noise members (the verdicts: 20)" in report.size_text(small)
    assert "the 1.5 m circle" in report.size_text(small)
    assert "a reduced run" in report.answer_markdown(small)


def test_the_c2_sentence_and_the_pairs_table_read_the_result_file():
    res = _full()
    text = report.c2_sentence(res)
    known = _stables(res)
    found = [m.group(0) for m in _NUMBER.finditer(text.replace("/", " "))]
    assert [x for x in found if x not in known and x.lstrip("+-") not in known] == []
    base = res["steady"]["sinusoid/all"]["comparisons"]["primary"]
    assert f"{stable(1000 * base['mean_a'])} mm" in text
    table = report.pairs_markdown(res)
    for a, b in res["params"]["pairs"]:
        c = res["comparisons"]["curvature"][f"{a}-{b}"]["primary"]
        assert f"| {a} − {b} | curvature" in table.replace("  ", " ") or stable(c["diff"]) in table
    # a lift that did not lift is named with the pairs it touches
    if res["lifts"]:
        who = {h["controller"] for h in res["lifts"]}
        assert all(c in report.lifts_sentence(res) for c in who)
