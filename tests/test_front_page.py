"""Page one (wmrcore.front_page): the finding's numbers and the claims' lines."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from wmrcore import front_page as fp
from wmrcore.experiments import CostRow, CostTable

CTRLS = ("C1", "C2", "C3", "C4", "C5", "C6")


def _table(experiment, case, n=8, seed=1):
    """C1, C5 and C6 equal (differences far inside 1 %), C3 5 % above, C4 twice C1."""
    rng = np.random.default_rng(seed)
    base = 1.0 + rng.uniform(0.0, 0.05, n)
    level = {"C1": 1.0, "C2": 1.02, "C3": 1.05, "C4": 2.0, "C5": 1.0005, "C6": 1.0003}
    rms = {"C1": 0.0027, "C2": 0.0185, "C3": 0.0026, "C4": 0.150, "C5": 0.0025,
           "C6": 0.0109}
    rows = [CostRow(experiment, case, "mce", "reference", "noise_free", "duration", 60.0)]
    for c in CTRLS:
        for m in range(n):
            rows += [CostRow(experiment, case, "mce", c, str(m), "cost_believed",
                             float(level[c] * base[m])),
                     CostRow(experiment, case, "mce", c, str(m), "rms_ss_believed",
                             rms[c])]
            if c == "C4":
                rows.append(CostRow(experiment, case, "mce", c, str(m),
                                    "cost_control_point_believed", float(0.9 * base[m])))
    return CostTable(rows, "hand-built")


def test_best_group_finds_the_equal_ones():
    b = fp.best_group(_table("sinusoid", "all"), "sinusoid", "all")
    assert b.lowest == "C1" and set(b.equal) == {"C1", "C5", "C6"}
    assert b.means["C3"] / b.means["C1"] - 1 == pytest.approx(0.05)
    assert str(b.comparisons["C3"].relation) == "higher"


def test_finding_numbers_come_from_the_tables():
    text = fp.finding_markdown(_table("sinusoid", "all"), _table("curvature", "sum"),
                               offset=0.15, t_ss=20.0)
    assert "C1, C5 and C6 are equal" in text
    assert "+5.00 % against C1 on the sinusoid" in text     # 3 significant digits
    assert "settles 150 mm off" in text and "2.00 times C1's" in text
    # C4 at its point a: 0.9 base against C3's 1.05 base → 0.9 / 1.05 − 1 = −14.3 %
    assert "costs -14.3 % against C3" in text
    assert "18.5 mm" in text and "2.50–2.70 mm for C1, C3 and C5" in text


def test_finding_prints_the_same_after_a_nudge_of_1e_6():
    """The numbers of page one's sentences differ between machines in their last digits;
    the sentences print 3 significant digits, so a 1e-6 relative nudge changes nothing."""
    def nudged(t):
        return CostTable([replace(r, value=r.value * (1 + 1e-6)) if r.controller == "C3"
                          else r for r in t.rows], "nudged")
    a, b = _table("sinusoid", "all"), _table("curvature", "sum")
    assert (fp.finding_markdown(nudged(a), nudged(b), offset=0.15, t_ss=20.0)
            == fp.finding_markdown(a, b, offset=0.15, t_ss=20.0))


def _verdicts(tmp_path):
    """Two typed verdicts of the engine on hand-built cost tables: C3 lowest on the
    sinusoid (refuted: 5 % above C1), and eq. 20's sample size."""
    from wmrcore.claims import versions
    from wmrcore.experiments.costs import write_cost_table

    v3 = versions.load_version("v3")
    t = _table("sinusoid", "all")
    rows = [*t.rows]
    Row = CostRow
    for c in CTRLS:
        for m in t.members("sinusoid", "all", "mce"):
            v = t.get("sinusoid", "all", "mce", c, m, "cost_believed")
            rows.append(Row("sinusoid", "all", "mce", c, m, "cost_true", v))
        rows.append(Row("sinusoid", "all", "mce", c, "noise_free", "cost_true",
                        t.get("sinusoid", "all", "mce", c, "0", "cost_believed")))
    write_cost_table(tmp_path / "experiment_costs_sinusoid.csv", rows, {}, None)
    return [v3.by_id(i).evaluate(tmp_path, v3.rule()) for i in ("sinusoid_c3_lowest",
                                                                 "sample_size")]


def test_claim_rows_link_their_blocks(tmp_path):
    low, n = _verdicts(tmp_path)
    md = fp.claims_markdown([n, low])
    assert "[Theorem 1: N = 1,000](#claim-sample-size)" in md
    # each row is the evidence's plain sentence, not its raw one-line reason
    assert n.evidence.sentence() in md and low.evidence.sentence() in md
    assert "N = 656 from eq. 20" in md and "1,000 ≥ 656: the paper's sample still suffices" in md
    assert "C3's cost 5.00 % above C1's (95 % interval" in md        # the deciding pair
    assert "C3 vs C1:" not in md and "?" not in md
    assert f"**{low.verdict}**" in md and low.verdict == "not reproduced"
    assert "{doc}" in fp.claims_markdown([n], anchors=False)
    from dataclasses import replace as _replace
    piped = _replace(low, short="C3 | lowest")
    assert "C3 \\| lowest" in fp.claims_markdown([piped])       # a pipe is escaped


def test_forest_rows_by_section(tmp_path):
    low, n = _verdicts(tmp_path)
    (s,) = fp.forest_rows([low, n], "sinusoid")
    assert s.claim_id == "sinusoid_c3_lowest" and s.label == "C3 vs C1"
    assert s.effect == pytest.approx(100 * low.evidence.deciding.rel)
    assert s.effect == pytest.approx(5.0, rel=1e-9)       # C3's level is 1.05 × C1's
    assert fp.forest_rows([low, n], "mce") == []        # sample size: Section 4.2, no effect
    with pytest.raises(ValueError, match="group must be"):
        fp.forest_rows([low], "nowhere")


def test_glossary_defines_every_linked_term_with_the_rules_numbers():
    from wmrcore.outcome import IntervalRule

    g = fp.glossary_markdown(IntervalRule(rel_min=0.02, floor_rms=0.003), tube=0.1,
                             n_trials=500)
    line = fp.terms_line()
    for label, term in fp.GLOSSARY_TERMS:
        assert f"({label})=" in g and f"**{term}** —" in g
        assert f"[{term}](#{label})" in line
    assert "2 % of the second controller's mean" in g and "3 mm of RMS" in g
    assert "10 cm around" in g and "500 random gain draws" in g
    assert "1 % of the second" in fp.glossary_markdown()        # the live rule by default


def test_physics_sentence_names_each_changed_verdict():
    from types import SimpleNamespace

    cell = {"anchor": "physics-cell-a", "friction": 1.0, "key": "k", "latency": 0,
            "mismatch": 0.0}
    grid = {"design": "full", "calibration_mismatch": [0.0], "friction": [1.0, 0.5],
            "latency": [0]}
    res = {"claims": ["a", "b"], "ensemble": 4, "grid": grid,
           "cells": [{"cell": cell, "verdicts": {"a": {"verdict": "reproduced"},
                                                 "b": {"verdict": "not reproduced"}}},
                     {"cell": {**cell, "friction": 0.5, "anchor": "physics-cell-b"},
                      "verdicts": {"a": {"verdict": "reproduced"},
                                   "b": {"verdict": "reproduced"}}}]}
    vs = [SimpleNamespace(id="a", short="A", verdict="reproduced"),
          SimpleNamespace(id="b", short="B", verdict="reproduced")]
    text = fp.physics_sentence(res, vs)
    assert "keeps 1 of the 2 Section 5 verdicts" in text
    assert "“B” is not reproduced there (reproduced on the primary robot; 1 of 2 cells" in text
    assert "“A”" not in text
