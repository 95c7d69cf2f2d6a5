"""A third of the words (issue 30): each built page's article text stays within its word
budget, kept in one file, ``book/word_budget.yml``.

The budget names every page of the book's top level: the main chapters with a budget each
and a budget for their total, the appendix pages (the API reference, the notebooks, the
records moved out of the chapters) with none.  A page the file does not name fails, so a
new chapter comes with its budget.  Words are counted in the article's visible text
(tests/test_book_leaks.py's ``article_text``: no sidebar, no code blocks).
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest
import yaml
from test_book_leaks import article_text

from wmrcore import paths

BUDGET_FILE = paths.BOOK / "word_budget.yml"
SKIP = {"genindex", "search", "py-modindex"}


def budget() -> dict:
    return yaml.safe_load(BUDGET_FILE.read_text(encoding="utf-8"))


def words(text: str) -> int:
    """Words of a text: whitespace-separated tokens with a letter or a digit."""
    return len(re.findall(r"\S*\w\S*", text))


def page_words(html: Path) -> dict[str, int]:
    return {p.stem: words(article_text(p.read_text(encoding="utf-8")))
            for p in sorted(html.glob("*.html")) if p.stem not in SKIP}


def test_the_budget_file_is_well_formed():
    b = budget()
    assert set(b) == {"main_total", "pages", "appendix"}
    assert all(isinstance(v, int) and v > 0 for v in b["pages"].values())
    assert not set(b["pages"]) & set(b["appendix"])
    assert sum(b["pages"].values()) >= b["main_total"] > 0
    for name in [*b["pages"], *b["appendix"]]:
        assert (paths.BOOK / f"{name}.md").is_file() or name == "index", name


def test_words_counts_tokens_not_markup():
    assert words("C3 costs +13.5 % — more than C1.") == 6
    assert words(article_text('<article class="bd-article"><p>one two</p>'
                              "<pre>not counted</pre></article>")) == 2


def test_every_page_within_its_budget(built_book: Path):
    b = budget()
    counts = page_words(built_book)
    unknown = sorted(set(counts) - set(b["pages"]) - set(b["appendix"]))
    assert not unknown, f"pages without a word budget in {BUDGET_FILE.name}: {unknown}"
    over = {k: (n, b["pages"][k]) for k, n in counts.items()
            if k in b["pages"] and n > b["pages"][k]}
    assert not over, "pages over their word budget (words, budget): " + repr(over)
    total = sum(n for k, n in counts.items() if k in b["pages"])
    assert total <= b["main_total"], (total, b["main_total"])


@pytest.mark.parametrize("name", ["intro", "reproduction", "maps"])
def test_the_long_records_live_in_the_appendix(name):
    """The per-claim blocks, the criteria texts, the v1/v2 records and the per-cell physics
    tables are appendix pages, linked from the chapter."""
    text = (paths.BOOK / f"{name}.md").read_text(encoding="utf-8")
    for moved in ("generated/claims_details.md", "generated/claims_criteria_v3.md",
                  "generated/claims_criteria_v2.md", "generated/claims_criteria.md",
                  "generated/claims_table.md", "generated/map_physics.md"):
        assert moved not in text, (name, moved)
    if name == "reproduction":
        assert "{doc}`claim_details`" in text and "{doc}`criteria_records`" in text
    if name == "maps":
        assert "{doc}`physics_cells`" in text
