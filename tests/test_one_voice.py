"""One voice (issue 30): every verdict or relation word a reader meets comes from the
current criteria (v3 with its erratum, ``claims.live_rule()``); the words of the retired
versions ("tie", "tie rule", "indistinguishable") appear only where a version labels them.

* **every chapter of the built book** (all but the API and source pages and the appendix
  notebooks; fixture ``built_book``): a retired word must sit in a block (paragraph, list
  item, table cell) that names v1 or v2, under a heading that does, or in a table column
  whose header does (the frozen v2/v1 columns);
* **the maps chapter** in particular: its MCE-ordering words are the engine's (no "tie",
  no "holds"/"fails" as a verdict on the ordering);
* **figure labels**: no plotting or map module writes a retired word into a figure, and
  the verdict colours of the forest plots cover the current words.
"""

from __future__ import annotations

import ast
import re
from html.parser import HTMLParser
from pathlib import Path

import pytest

from wmrcore import paths
from wmrcore.claims.page import ABBREVIATIONS, VERDICTS_V3, sensitivity_markdown
from wmrcore.outcome import Outcome

ROOT = paths.REPO_ROOT
RETIRED = re.compile(r"\bindistinguishable\b|\btie rule\b|\bties?\b|\btied\b", re.I)
VERSION = re.compile(r"\bv[12]\b|\bv[12]’s\b|\bv[12]'s\b")
#: the maps chapter's MCE ordering read by a retired rule or in its own words
MAPS_OLD = re.compile(r"under the tie rule|indistinguishable here in|\bordering (holds|fails)\b"
                      r"|\b(holds|fails) in \d+ of \d+ cells", re.I)
SKIP_PAGES = {"api", "source", "genindex", "search", "py-modindex"}
BLOCKS = {"p", "li", "td", "th", "dt", "dd", "caption", "figcaption", "summary"}


class _Blocks(HTMLParser):
    """The article's text blocks, each with its headings and (in a table) its column's
    header."""

    def __init__(self) -> None:
        super().__init__(convert_charrefs=True)
        self.in_article = 0
        self.skip = 0
        self.skip_tags: list[str] = []
        self.headings: dict[int, str] = {}
        self.heading: list[str] | None = None
        self.level = 0
        self.stack: list[list[str]] = []
        self.blocks: list[tuple[str, str, str]] = []   # (text, headings, column header)
        self.header_row: list[str] = []
        self.in_thead = False
        self.col = -1
        self.in_td = False

    def handle_starttag(self, tag, attrs):
        cls = dict(attrs).get("class") or ""
        if tag == "article" and "bd-article" in cls:
            self.in_article += 1
        if not self.in_article:
            return
        if self.skip or tag in ("script", "style", "pre") or "headerlink" in cls:
            self.skip_tags.append(tag)          # skipped, with everything inside it
            self.skip = len(self.skip_tags)
            return
        if re.fullmatch(r"h[1-6]", tag):
            self.heading, self.level = [], int(tag[1])
        if tag == "thead":
            self.in_thead, self.header_row = True, []
        if tag == "tr":
            self.col = -1
        if tag in ("td", "th"):
            self.col += 1
            self.in_td = tag == "td"
        if tag in BLOCKS:
            self.stack.append([])

    def handle_endtag(self, tag):
        if not self.in_article:
            return
        if tag == "article":
            self.in_article -= 1
        if self.skip:
            if tag == self.skip_tags[-1]:
                self.skip_tags.pop()
                self.skip = len(self.skip_tags)
            return
        if re.fullmatch(r"h[1-6]", tag) and self.heading is not None:
            lvl = int(tag[1])
            self.headings = {k: v for k, v in self.headings.items() if k < lvl}
            self.headings[lvl] = " ".join("".join(self.heading).split())
            self.heading = None
        if tag == "thead":
            self.in_thead = False
        if tag in BLOCKS and self.stack:
            text = " ".join("".join(self.stack.pop()).split())
            if tag == "th" and self.in_thead:
                self.header_row.append(text)
            col = (self.header_row[self.col] if self.in_td and 0 <= self.col
                   < len(self.header_row) else "")
            if tag in ("td", "th"):
                self.in_td = False
            self.blocks.append((text, " / ".join(self.headings.values()), col))

    def handle_data(self, data):
        if not self.in_article or self.skip:
            return
        if self.heading is not None:
            self.heading.append(data)
        for s in self.stack:
            s.append(data)


def blocks(page_html: str) -> list[tuple[str, str, str]]:
    p = _Blocks()
    p.feed(page_html)
    return p.blocks


def _chapters(html: Path) -> list[Path]:
    return sorted(p for p in html.glob("*.html") if p.stem not in SKIP_PAGES)


def unlabelled_retired_words(page_html: str) -> list[str]:
    """Every retired word of a page outside a block, heading or column that names its
    version."""
    out = []
    for text, heads, col in blocks(page_html):
        if not RETIRED.search(text):
            continue
        if VERSION.search(text) or VERSION.search(heads) or VERSION.search(col):
            continue
        m = RETIRED.search(text)
        out.append(f"[{heads}] …{text[max(0, m.start() - 80):m.end() + 40]}…")
    return out


def test_the_block_reader_sees_headings_and_columns():
    page = ('<article class="bd-article"><h2>Criteria v2 and their verdicts</h2>'
            "<p>a tie under the tie rule</p><h2>Now</h2><p>two are tied</p>"
            "<table><thead><tr><th>Claim</th><th>v2 (frozen)</th></tr></thead><tbody>"
            "<tr><td>X</td><td>indistinguishable here</td></tr>"
            "<tr><td>indistinguishable Y</td><td>z</td></tr></tbody></table></article>")
    hits = unlabelled_retired_words(page)
    assert len(hits) == 2 and "two are tied" in hits[0] and "indistinguishable Y" in hits[1]


def test_the_v3_sensitivity_legend_names_only_the_words_it_shows():
    from types import SimpleNamespace

    vs = [SimpleNamespace(id="a", short="A")]
    sens = {"grid": {"1/1": {"a": "reproduced"}, "2/1": {"a": "undecided here"}},
            "rels_pct": [1, 2], "floors_mm": [1], "windows_s": [], "window": {}}
    text = sensitivity_markdown(sens, vs)
    assert "R = reproduced" in text and "U = undecided here" in text
    assert "indistinguishable" not in text and "N = not reproduced" not in text


def test_every_current_verdict_has_a_forest_colour():
    from wmrcore.plotting import forest

    colours = next(v for k, v in vars(forest).items()
                   if isinstance(v, dict) and "reproduced" in v and "partly" in v)
    assert {str(o) for o in VERDICTS_V3} <= set(colours)
    assert set(ABBREVIATIONS) >= set(VERDICTS_V3)


def _string_literals(path: Path) -> list[tuple[int, str]]:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    doc_ids = {id(n.body[0].value) for n in ast.walk(tree)
               if isinstance(n, (ast.Module, ast.FunctionDef, ast.ClassDef))
               and n.body and isinstance(n.body[0], ast.Expr)
               and isinstance(n.body[0].value, ast.Constant)}
    return [(n.lineno, n.value) for n in ast.walk(tree)
            if isinstance(n, ast.Constant) and isinstance(n.value, str) and id(n) not in doc_ids]


#: string literals that may carry a retired word: the forest plot's colour of the frozen
#: v2 verdict (a v2 record drawn beside v3 keeps its word)
ALLOWED = {("forest.py", "indistinguishable here")}


@pytest.mark.parametrize("folder", ["plotting", "maps"])
def test_no_figure_label_carries_a_retired_word(folder):
    hits = []
    for f in sorted((ROOT / "wmrcore" / folder).glob("*.py")):
        for line, s in _string_literals(f):
            if RETIRED.search(s) and (f.name, s) not in ALLOWED:
                hits.append(f"{f.name}:{line}: {s!r}")
    assert not hits, "\n".join(hits)


def test_every_chapter_speaks_with_the_current_criteria(built_book: Path):
    hits = []
    for p in _chapters(built_book):
        hits += [f"{p.stem}: {h}" for h in unlabelled_retired_words(p.read_text("utf-8"))]
    assert not hits, f"{len(hits)} retired words without a version label:\n" + "\n".join(
        hits[:25])


def test_maps_chapter_reads_the_mce_ordering_by_the_engine(built_book: Path):
    page = (built_book / "maps.html").read_text("utf-8")
    text = " ".join(t for t, _, _ in blocks(page))
    assert not MAPS_OLD.search(text), MAPS_OLD.search(text)
    # the ordering's verdicts are the engine's words
    m = re.search(r"C3 < C2 < C1 \(interval rule\) is reproduced in \d+, not reproduced in "
                  r"\d+ and undecided here in \d+", text)
    assert m, "the maps chapter states the ordering's verdict counts in the engine's words"
    assert str(Outcome.UNDECIDED_HERE) in text
