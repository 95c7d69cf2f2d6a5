"""The pieces behind the reader's book (issue 20), without building it: the book's copy of
an executed notebook, the animation player made offline, the font size recorded in each
figure, the revision footer and the full-size labels."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import matplotlib
import pytest
from PIL import Image

from wmrcore.pipeline import full, present, revision
from wmrcore.plotting import animation, legibility, style

ROOT = Path(__file__).resolve().parents[1]


def _nb(*cells):
    return {"cells": list(cells), "metadata": {}, "nbformat": 4, "nbformat_minor": 5}


def _code(src, tags=()):
    return {"cell_type": "code", "source": src, "metadata": {"tags": list(tags)},
            "outputs": [{"output_type": "stream", "name": "stdout", "text": "1.0000\n"}],
            "execution_count": 1}


def test_present_folds_parameters_and_drops_the_nbval_marker():
    nb = _nb(_code(["seed = 1\n"], ["parameters"]), _code(["seed = 2\n"], ["injected-parameters"]),
             _code(["# NBVAL_CHECK_OUTPUT\n", "print(f'{x:.4f}')\n"]), _code(["x = 1\n"]))
    out = present.present(nb)
    assert "hide-input" in out["cells"][0]["metadata"]["tags"]
    assert "hide-input" in out["cells"][1]["metadata"]["tags"]
    assert out["cells"][2]["source"] == ["print(f'{x:.4f}')\n"]
    assert "nbval-summary" in out["cells"][2]["metadata"]["tags"]
    assert out["cells"][2]["outputs"] == nb["cells"][2]["outputs"]     # outputs untouched
    assert out["cells"][3] == nb["cells"][3]
    assert nb["cells"][2]["source"][0] == "# NBVAL_CHECK_OUTPUT\n"      # the input is a copy


def test_present_json_keeps_a_committed_notebook_valid():
    src = (ROOT / "notebooks" / "tab2_controllers.ipynb").read_bytes()
    out = json.loads(present.present_json(src))
    assert len(out["cells"]) == len(json.loads(src)["cells"])
    text = json.dumps(out)
    assert "NBVAL_CHECK_OUTPUT" not in text
    assert any("hide-input" in c["metadata"].get("tags", []) for c in out["cells"])


def test_offline_player_removes_the_cdn_and_every_icon():
    fig, ax = style.new_figure()
    (line,) = ax.plot([0, 1], [0, 1])
    from matplotlib.animation import FuncAnimation

    anim = FuncAnimation(fig, lambda i: (line.set_xdata([0, i]),), frames=2)
    raw = anim.to_jshtml()
    assert "font-awesome" in raw                   # matplotlib still writes the CDN link
    html = animation.offline_player(raw)
    assert "http://" not in html and "https://" not in html
    assert 'class="fa ' not in html
    assert html.count('aria-hidden="true"') == 9   # the nine buttons keep a glyph each
    with pytest.raises(ValueError, match="not made offline"):
        animation.offline_player(raw.replace('<i class="fa fa-plus"></i>',
                                             '<i class="fa fa-new"></i>'))


def test_save_figure_records_the_smallest_font(tmp_path):
    fig, ax = style.new_figure()
    ax.plot([0, 1], [0, 1], label="a")
    ax.set_xlabel("x [m]")
    ax.legend(fontsize=7.5)
    ax.set_title("t", fontsize=14)
    p = style.save_figure(fig, "figxx_test", tmp_path)
    with Image.open(p) as im:
        assert float(im.text[style.MIN_FONT_KEY]) == 7.5
        assert float(im.text[style.DPI_KEY]) == matplotlib.rcParams["savefig.dpi"]


def test_rendered_font_px_closed_form():
    # 9 pt at 130 dpi = 16.25 px in the file; shown at half its width: 8.125 px
    assert legibility.rendered_font_px(9, 130, 1000, 500) == pytest.approx(9 * 130 / 72 / 2)


def test_revision_is_the_checkout_head():
    head = subprocess.run(["git", "rev-parse", "HEAD"], cwd=ROOT, capture_output=True,
                          text=True, check=True).stdout.strip()
    rev = revision.revision()
    assert rev.commit == head and rev.short == head[:7]
    assert len(rev.date) == 20 and rev.date.endswith("Z")
    md, foot = revision.source_markdown(rev), revision.footer_html(rev)
    assert head in md and "make book" in md and "make book-full" in md
    assert rev.short in foot and "make book-full" in foot


def test_full_size_snippets_say_reduced_or_show_the_full_run():
    for st in full.FULL_STUDIES:
        assert st.params.is_file(), f"{st.params} missing"
        for fig in st.figures:
            text = full.snippet(st, fig)
            if full.has_full(st, fig):
                assert f"figures/full/{st.name}/{fig}" in text and "Full size" in text
                # the reduced figure above it still says what it is
                assert text.startswith("*Reduced size above:*") and st.reduced in text
            else:
                assert text.startswith("*Reduced size.*")
                assert f"notebooks/params/{st.name}.full.yaml" in text


def test_every_reduced_figure_is_labelled_in_its_chapter():
    """Each figure of a study with a full-size file is followed in its chapter by the
    snippet that labels it (or shows the full run)."""
    chapters = {p.name: p.read_text(encoding="utf-8") for p in (ROOT / "book").glob("*.md")}
    for st in full.FULL_STUDIES:
        for fig in st.figures:
            hits = [n for n, t in chapters.items() if f"figures/{fig}" in t]
            assert hits, f"{fig} is in no chapter"
            for n in hits:
                t = chapters[n]
                after = t[t.index(f"figures/{fig}"):]
                nxt = after.find("```{figure}", 10)
                block = after if nxt < 0 else after[:nxt]
                assert f"generated/full_{Path(fig).stem}.md" in block, (
                    f"{n}: {fig} is not followed by its full-size label")


def test_a_presented_copy_keeps_its_summary_cells_for_the_check():
    """The book's copy drops the marker line; the check still finds the same summary cells
    (by the tag the copy carries), in the same order, with the same outputs."""
    root = Path(__file__).resolve().parents[1]
    nb = json.loads((root / "notebooks" / "fig02-05_monte_carlo.ipynb").read_text("utf-8"))
    out = present.present(nb)
    src_cells = [c for c in nb["cells"] if present.is_summary_cell(c)]
    copy_cells = [c for c in out["cells"] if present.is_summary_cell(c)]
    assert src_cells and len(copy_cells) == len(src_cells)
    assert [c["outputs"] for c in copy_cells] == [c["outputs"] for c in src_cells]
    assert not any(present.NBVAL_MARKER in "".join(c["source"]) for c in copy_cells)
