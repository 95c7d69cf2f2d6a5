"""Every page that prints a claim's verdict prints the same word: the engine's current one.

Read: the committed ``data/results/claims.json`` (the current verdicts, their typed
evidence and their machine-readable records), every generated snippet
(``book/generated/*.md`` where a run has made them, and the snippets rendered here from
the reference results), the claims notebook's printed summary, and the built HTML pages
where the book has been built.  A "Verdict" column of a table and a claim block's title
carry the current word; the frozen v2 and v1 columns are exempt.
"""

from __future__ import annotations

import html
import json
import re

import pytest

from wmrcore import claims, paths, store
from wmrcore.claims import page, versions
from wmrcore.outcome import Outcome

ROOT = paths.REPO_ROOT
CURRENT = store.read_result_json(paths.RESULTS / "claims.json")
WORD = {v["short"]: v["verdict"] for v in CURRENT}


def _tables(text: str):
    """``(header, rows)`` of every GitHub pipe table in ``text``."""
    lines = text.splitlines()
    i = 0
    while i < len(lines) - 1:
        if lines[i].startswith("|") and re.fullmatch(r"\|[-:| ]+\|", lines[i + 1].strip()):
            head = [c.strip() for c in lines[i].strip().strip("|").split("|")]
            rows, j = [], i + 2
            while j < len(lines) and lines[j].startswith("|"):
                rows.append([c.strip() for c in re.split(r"(?<!\\)\|",
                                                         lines[j].strip().strip("|"))])
                j += 1
            yield head, rows
            i = j
        else:
            i += 1


def verdict_mentions(text: str) -> list[tuple[str, str]]:
    """``(claim short, verdict word)`` wherever ``text`` states a claim's current verdict:
    the "Verdict…" column of a table, and a claim block's dropdown title."""
    found = []
    for head, rows in _tables(text):
        cols = [k for k, h in enumerate(head) if h.startswith("Verdict")]
        for r in rows:
            short = r[0].replace("\\|", "|").removesuffix(" (moves)")
            for k in cols:
                m = re.match(r"\*\*(.+?)\*\*", r[k])
                if short in WORD and m:
                    found.append((short, m.group(1)))
    for m in re.finditer(r"^:::\{dropdown\} (.+) — (.+)$", text, re.M):
        if m.group(1) in WORD:
            found.append((m.group(1), m.group(2)))
    return found


@pytest.fixture(scope="module")
def rendered() -> dict[str, str]:
    out = paths.outputs(None)
    v1, v2 = claims.v1_verdicts(), claims.v2_verdicts()
    v3 = versions.load_version("v3")
    cur = v3.evaluate(out, history={"v1": v1, "v2": v2})
    return {"verdict_summary.md": page.summary_markdown(cur),
            "claims_compact.md": page.compact_table_markdown(cur),
            "claims_moves.md": page.moves_markdown(cur, v2),
            "claims_erratum.md": page.erratum_markdown(v3.section, cur),
            "claims_details.md": page.details_markdown(cur, v3.section, v2, v1),
            "verdict_counts.md": page.counts_markdown(cur, v2, v1)}


def test_the_engine_reproduces_the_committed_verdicts(rendered):
    out = paths.outputs(None)
    v3 = versions.load_version("v3").evaluate(out)
    assert {v.short: str(v.verdict) for v in v3} == WORD
    for v in CURRENT:
        assert v["record"]["verdict"] == v["verdict"] and v["record"]["id"] == v["id"]
        assert Outcome(v["verdict"]) in page.VERDICTS_V3
        typed = claims.Verdict.from_dict(v)        # the committed file reads back typed
        assert typed.evidence.outcome == v["verdict"] and typed.sentence() == v["sentence"]


def test_rendered_pages_agree(rendered):
    seen = set()
    for name, text in rendered.items():
        for short, word in verdict_mentions(text):
            assert word == WORD[short], (name, short)
            seen.add(short)
    assert seen == set(WORD)              # every claim appears with its verdict somewhere
    counts = rendered["verdict_counts.md"]
    for k in page.VERDICTS_V3:
        n = sum(w == k for w in WORD.values())
        if n or k != Outcome.PARTLY:
            assert f"**{n} {k}**" in counts


GENERATED = sorted((ROOT / "book" / "generated").glob("*.md"))


@pytest.mark.skipif(not GENERATED, reason="no generated snippets (the book was not run)")
def test_generated_snippets_agree():
    for f in GENERATED:
        for short, word in verdict_mentions(f.read_text(encoding="utf-8")):
            assert word == WORD[short], (f.name, short)


def test_the_notebook_prints_the_current_verdicts():
    nb = json.loads((paths.NOTEBOOKS / "claims.ipynb").read_text(encoding="utf-8"))
    text = "".join("".join(o.get("text", "")) for c in nb["cells"] if c["cell_type"] == "code"
                   for o in c.get("outputs", []))
    by_id = {v["id"]: v["verdict"] for v in CURRENT}
    printed = dict(re.findall(r"^(\w+): (.+?) \(v2, frozen: ", text, re.M))
    assert printed == by_id


def test_built_chapter_agrees(built_book):
    """The built appendix of the claims (the scratch copy's book, conftest.py) titles every
    claim block with its current verdict, and with no other."""
    page_html = (built_book / "claim_details.html").read_text(encoding="utf-8")
    text = html.unescape(re.sub(r"<[^>]+>", "", page_html))
    text = text.replace("\u2019", "'")          # Sphinx's smart quotes: C1’s -> C1's
    for short, word in WORD.items():
        titles = re.findall(re.escape(short) + r" — ([a-z ]+?)\s*$", text, re.M)
        assert titles and set(titles) == {word}, short


def test_one_run_mce_ordering_is_judged_by_the_engine():
    """The MCE chapter's sentence on C3 < C2 < C1 comes from the interval rule: a ranking
    is labelled descriptive, the verdict is the engine's (by hand: the point differences
    of the minima against the margin)."""
    from wmrcore import mce
    from wmrcore.outcome import IntervalRule

    res = mce.run(n_trials=6, seed=3, plant="kinematic", tf=5.0)
    o = mce.minima_ordering(res)
    rule = IntervalRule()
    want = []
    for a, b in (("C3", "C2"), ("C2", "C1")):
        d = res.min_cost(a) - res.min_cost(b)
        m = rule.margin(res.min_cost(b), 5.0)
        want.append("equal" if abs(d) < m else "lower" if d < -m else "higher")
    assert [str(c.relation) for c in o["comparisons"]] == want
    # intersection–union by hand: both links lower — reproduced; else refuted (one value
    # each: no interval, so never undecided)
    by_hand = "reproduced" if want == ["lower", "lower"] else "not reproduced"
    assert o["verdict"] == by_hand
    text = mce.findings_markdown(res, mce.paper_table1())
    assert "(descriptive, one run)" in text and f"— {o['verdict']} in this run" in text


def test_compact_table_has_the_physics_column_from_the_committed_study():
    from wmrcore.maps import physics, physics_report
    out = paths.outputs(None)
    cur = versions.load_version("v3").evaluate(out)
    res = physics.stored_study()
    col = physics_report.compact_column(res)
    text = page.compact_table_markdown(cur, (physics_report.COMPACT_HEADER, col))
    head, rows = next(iter(_tables(text)))
    k = head.index(physics_report.COMPACT_HEADER)
    assert head[k - 1].startswith("Verdict") and head[-2:] == ["v2 (frozen)", "v1 (frozen)"]
    nominal = res["cells"][0]["verdicts"]
    by_short = {v.short: v.id for v in cur}
    judged = 0
    for r in rows:
        cid = by_short[r[0].replace("\\|", "|")]
        if cid in res["claims"]:
            assert r[k].startswith(f"**{nominal[cid]['verdict']}**"), cid
            assert "{ref}`" in r[k]
            judged += 1
        else:
            assert r[k] == "—", cid          # outside the physics reading (MCE, Section 3)
    assert judged == len(res["claims"])


def test_mce_ordering_verdict_is_the_same_on_the_default_and_the_full_size_run():
    """The MCE chapter says the ordering's verdict does not depend on which committed
    repeatability run is judged (10 repetitions by default, 100 at full size)."""
    from wmrcore.claims.inputs import Inputs
    if paths.full_size_reference("mce_repeatability.csv") is None:
        pytest.skip("no committed full-size repeatability run")
    v3 = versions.load_version("v3")
    crit, rule = v3.by_id("mce_ordering"), v3.rule()
    full = crit.evaluate(Inputs(paths.outputs(None)), rule)
    default = crit.evaluate(Inputs([paths.RESULTS]), rule)
    assert full.ours.startswith("100 repeated MCEs") and default.ours.startswith("10 repeated")
    assert full.verdict == default.verdict
