"""The figure map covers every figure and table of the paper, from the registry."""

from __future__ import annotations

import re

from wmrcore import paths
from wmrcore.pipeline import book, figure_map
from wmrcore.pipeline.registry import NotebookSpec, Registry, default_registry

# the paper's results: Figs. 2-14 and Tables 1-2 (an independent copy of the list)
PAPER = [f"Fig. {i}" for i in range(2, 15)] + ["Table 1", "Table 2"]


def test_every_paper_item_has_one_notebook_chapter_and_file():
    assert list(figure_map.PAPER_ITEMS) == PAPER
    items = figure_map.paper_items()
    assert sorted(items) == sorted(PAPER)
    rows = {r[0]: r for r in figure_map.figure_map_rows()}
    for item in PAPER:
        paper, chapter, notebook, files, data, params = rows[item]
        assert "not generated" not in notebook, item
        spec = items[item]
        assert (paths.BOOK / f"{spec.chapter}.md").is_file(), item
        assert spec.chapter in chapter and spec.name in notebook
        assert params.startswith("defaults")
        assert all(f"`data/{w}`" in data for w in spec.writes)
        if item.startswith("Fig."):
            n = int(item.split()[1])
            assert re.search(rf"`figures/fig{n:02d}_\w+\.png`", files), (item, files)
        else:
            n = item.split()[1]
            assert f"`generated/table{n}.md`" in files, (item, files)


def test_the_photograph_says_what_stands_in():
    rows = {r[0]: r for r in figure_map.figure_map_rows()}
    assert "stands in for the photograph" in rows["Fig. 6"][3]
    assert "fig06_robot_model.png" in rows["Fig. 6"][3]
    text = figure_map.figure_map_markdown()
    assert "- Fig. 6: a photograph of the Pioneer 3-AT" in text


def test_items_land_in_their_chapters():
    items = figure_map.paper_items()
    assert items["Table 1"].chapter == "monte_carlo"
    assert items["Table 2"].chapter == "model_controllers"
    assert {items[f"Fig. {i}"].name for i in (7, 8, 9, 10)} == {"fig07-10_sinusoid"}
    assert {items[f"Fig. {i}"].name for i in (11, 12, 13, 14)} == {"fig11-14_curvature"}


def test_a_missing_item_shows_and_a_double_claim_is_refused():
    reg = Registry([NotebookSpec("x", paper=("Fig. 2",), chapter="monte_carlo",
                                 figures=("fig02_a.png",))])
    rows = {r[0]: r for r in figure_map.figure_map_rows(reg)}
    assert rows["Fig. 3"][2] == "not generated"
    assert "`figures/fig02_a.png`" in rows["Fig. 2"][3]
    two = Registry([NotebookSpec("x", paper=("Fig. 2",)), NotebookSpec("y", paper=("Fig. 2",))])
    try:
        figure_map.paper_items(two)
    except ValueError as exc:
        assert "Fig. 2" in str(exc)
    else:
        raise AssertionError("a paper item claimed twice must be refused")


def test_links_only_to_pages_that_exist(tmp_path):
    (tmp_path / "monte_carlo.md").write_text("# MCE\n")
    text = figure_map.figure_map_markdown(book=tmp_path)
    assert "{doc}`monte_carlo`" in text
    assert "{doc}`experiments`" not in text and "`experiments`" in text
    assert "{doc}`fig07" not in text        # no executed notebooks in tmp_path


def test_book_page_includes_the_generated_map():
    text = (paths.BOOK / "figure_map.md").read_text(encoding="utf-8")
    assert "generated/figure_map.md" in text
    assert "figure_map" in book.CHAPTERS


def test_toc_order_and_existing_chapters_only():
    assert book.CHAPTERS == ("model_controllers", "convergence", "robot_model",
                             "monte_carlo", "experiments", "maps", "reproduction", "why_c3",
                             "errata", "studies", "own_controller", "rerunning", "reproducibility",
                             "figure_map", "api", "source", "claim_details",
                             "criteria_records", "physics_cells")
    text = book.toc()
    for ch in book.CHAPTERS:
        present = (paths.BOOK / f"{ch}.md").is_file()
        assert (f"- file: {ch}\n" in text) == present, ch
    assert "- file: appendix" in text
    default_registry()       # the toc's appendix order is the registry's
