"""Leak tests: raw strings that reached a reader once must not come back (issue 30).

Each kind is tested twice where it can be: on the sources that make it (the generated
Markdown rendered from the committed results, the chapter sources, the bibliography), which
needs no build, and on the visible article text of the built book (fixture ``built_book``,
conftest.py; ``WMR_TEST_SKIP_BUILD=1`` reads ``_build/html``).

* **page one's raw engine output** — a question without its answer ("… of our MCE
  minimum?"), "fails in sinusoid/all no", a percentage in powers of ten ("1.10 × 10³ %"),
  "direction: above 1", the ASCII gain name "kpsi";
* **the criteria's ASCII** — "CPhi", "+-", "sqrt(" and labels in capitals ("REVISED AFTER
  …") in every chapter that renders a criteria text;
* **raw LaTeX in the references** — ``\\texttt``;
* **stale robot-chapter text** — "running Section 5 on it is the next step" and the cost
  estimate for 21 members.
"""

from __future__ import annotations

import html as _html
import re
from pathlib import Path

import pytest

from wmrcore import claims, front_page, paths, store
from wmrcore.claims import page, versions
from wmrcore.claims.typeset import typeset

ROOT = Path(__file__).resolve().parents[1]
BOOK = ROOT / "book"

#: page one: the raw forms of the engine's words (issue 30)
PAGE_ONE_RAW = {
    "a question without its answer": re.compile(r"\?"),
    "a raw reading list": re.compile(r"\bfails in \w+/\w+"),
    "a percentage in powers of ten": re.compile(r"× 10[⁰¹²³⁴⁵⁶⁷⁸⁹]+ %"),
    "a raw direction field": re.compile(r"direction: (above|below)"),
    "an ASCII gain name": re.compile(r"\bkpsi\b"),
}
#: every chapter: the criteria files' ASCII and capitals
CRITERIA_RAW = {
    "ASCII CPhi": re.compile(r"\bCPhi"),
    "ASCII +-": re.compile(r"\+-(?!\d*\s*\d+\s*\])"),
    "ASCII sqrt": re.compile(r"\bsqrt\("),
    "a label in capitals": re.compile(r"\bREVISED AFTER\b|\bWERE SEEN\b"),
}
LATEX_RAW = re.compile(r"\\texttt|\\textit|\\emph\{")
STALE_ROBOT = {
    "the next step": re.compile(r"running\s+Section\s+5\s+on\s+it\s+is\s+the\s+next\s+step"),
    "21 members": re.compile(r"×\s*21\s+ensemble\s+members|21\s+ensemble\s+members"),
}


def _hits(text: str, patterns: dict[str, re.Pattern]) -> list[str]:
    out = []
    for what, pat in patterns.items():
        for m in pat.finditer(text):
            out.append(f"{what}: …{text[max(0, m.start() - 60):m.end() + 30]}…")
    return out


# ------------------------------------------------------------------ sources


@pytest.fixture(scope="module")
def committed() -> dict[str, list]:
    out = paths.outputs(None)
    v1, v2 = claims.v1_verdicts(), claims.v2_verdicts()
    return {"v3": [claims.Verdict.from_dict(r)
                   for r in store.read_result_json(out.input("claims.json"))],
            "v2": v2, "v1": v1}


def test_page_one_rows_are_sentences_without_raw_strings(committed):
    md = front_page.claims_markdown(committed["v3"])
    assert not _hits(md, PAGE_ONE_RAW), _hits(md, PAGE_ONE_RAW)
    for v in committed["v3"]:
        assert v.evidence.sentence() in md.replace("\\|", "|")
    # the raw one-line reasons are what page one showed before; they are not its rows
    assert "C3 vs C1: C3 is" not in md


def test_criteria_texts_render_without_ascii_or_capitals(committed):
    v3 = versions.load_version("v3")
    reg = claims.load_claims()
    texts = {"criteria v3": page.criteria_version_markdown(v3.section),
             "criteria v2": page.criteria_version_markdown(reg["criteria_v2"]),
             "criteria v1": claims.criteria_markdown(reg),
             "erratum": page.erratum_markdown(v3.section, committed["v3"]),
             "details": page.details_markdown(committed["v3"], v3.section, committed["v2"],
                                              committed["v1"]),
             "moves": page.moves_markdown(committed["v3"], committed["v2"])}
    raw = "\n".join(str(x) for x in v3.section.values())
    assert "CPhi" in raw or "+-" in raw      # the criteria file itself keeps its ASCII
    for name, text in texts.items():
        assert not _hits(text, CRITERIA_RAW), (name, _hits(text, CRITERIA_RAW)[:5])


def test_typeset_changes_characters_not_meaning():
    assert typeset("a cost CPhi over t_f is 1/2 t_f RMS^2, 20 % +- 5 %") == \
        "a cost CΦ over t_f is ½ t_f RMS², 20 % ± 5 %"
    assert typeset("1 - sqrt(CPhi_a / CPhi_b)") == "1 − √(CΦ_a / CΦ_b)"
    assert typeset("2026-12-18, REVISED AFTER THE V2 VERDICTS WERE SEEN, for") == \
        "2026-12-18, revised after the v2 verdicts were seen, for"
    assert typeset("C1 RMS EKF MCE") == "C1 RMS EKF MCE"        # acronyms stay
    assert typeset("x+-1") == "x±1"


def test_references_have_no_raw_latex():
    bib = (BOOK / "references.bib").read_text(encoding="utf-8")
    assert not LATEX_RAW.search(bib), LATEX_RAW.search(bib)


def test_robot_chapter_has_no_stale_text():
    text = (BOOK / "robot_model.md").read_text(encoding="utf-8")
    assert not _hits(text, STALE_ROBOT), _hits(text, STALE_ROBOT)


# ------------------------------------------------------------------ the built book


def article_text(page_html: str) -> str:
    """The article's visible text (the page's main column, without the sidebar, the
    header, scripts, styles and code blocks)."""
    m = re.search(r'<article\b[^>]*class="[^"]*bd-article[^"]*"[^>]*>(.*?)</article>',
                  page_html, re.S)
    t = m.group(1) if m else page_html
    t = re.sub(r"<(script|style|pre)\b.*?</\1>", " ", t, flags=re.S | re.I)
    t = re.sub(r'<span class="headerlink".*?</span>|<a class="headerlink".*?</a>', " ", t,
               flags=re.S)
    return _html.unescape(re.sub(r"<[^>]+>", " ", t))


def _chapters(html: Path) -> list[Path]:
    return sorted(p for p in html.glob("*.html")
                  if p.stem not in ("genindex", "search", "api", "source", "py-modindex"))


def test_page_one_html_has_no_raw_engine_output(built_book: Path):
    text = article_text((built_book / "intro.html").read_text(encoding="utf-8"))
    i = text.find("Claim by claim")
    j = text.find("Words used on this page", i)
    assert i >= 0 and j > i
    rows = text[i:j]
    hits = _hits(rows, PAGE_ONE_RAW)
    assert not hits, "\n".join(hits[:20])


def test_chapters_html_have_no_criteria_ascii(built_book: Path):
    hits = []
    for p in _chapters(built_book):
        hits += [f"{p.name}: {h}" for h in _hits(article_text(p.read_text("utf-8")),
                                                 CRITERIA_RAW)]
    assert not hits, "\n".join(hits[:20])


def test_references_and_robot_chapter_html_clean(built_book: Path):
    hits = []
    for p in _chapters(built_book):
        text = article_text(p.read_text("utf-8"))
        hits += [f"{p.name}: raw LaTeX …{text[m.start() - 40:m.end() + 30]}…"
                 for m in LATEX_RAW.finditer(text)]
    robot = article_text((built_book / "robot_model.html").read_text("utf-8"))
    hits += _hits(robot, STALE_ROBOT)
    assert not hits, "\n".join(hits[:20])
