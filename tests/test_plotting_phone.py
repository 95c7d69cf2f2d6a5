"""Phone variants of figures (wmrcore.plotting.phone, issue 31): a figure too wide to be
legible in a phone's column gets ``<name>.phone.png`` with its panels stacked, legible in
the column; the figure itself is left as it was; the bytes are deterministic."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

from wmrcore.plotting import phone
from wmrcore.plotting.legibility import DPI_KEY, LEGIBLE_PX, MIN_FONT_KEY
from wmrcore.plotting.style import apply_style, legend_below, new_figure, save_figure


def _legible(png) -> float:
    with Image.open(png) as im:
        pt, dpi = float(im.text[MIN_FONT_KEY]), float(im.text[DPI_KEY])
        return im.width * LEGIBLE_PX / (pt * dpi / 72.0)


def _grid(nrows: int, ncols: int):
    apply_style()
    fig, axs = new_figure(nrows, ncols, figsize=(3.6 * ncols, 2.6 * nrows + 1.0),
                          layout="constrained", squeeze=False, sharey=True)
    t = np.linspace(0.0, 10.0, 101)
    for i, ax in enumerate(axs.flat):
        for k in range(6):
            ax.plot(t, np.sin(t + k), label=f"C{k + 1}")
        ax.set_title(f"({'abcdef'[i]}) a panel title long enough to need its width",
                     loc="left", fontsize=9.5)
        ax.set_xlabel("t [s]")
    legend_below(fig, ncol=6)
    return fig, axs


def test_wide_figure_gets_a_legible_stacked_phone_variant(tmp_path):
    fig, axs = _grid(1, 3)
    size = tuple(fig.get_size_inches())
    path = save_figure(fig, "fig99_test", tmp_path)
    ph = phone.phone_path(path)
    assert ph.name == "fig99_test.phone.png" and ph.is_file()
    assert _legible(path) > phone.PHONE_COLUMN_PX          # the desktop image needs it
    assert _legible(ph) <= phone.PHONE_COLUMN_PX           # the phone one is legible
    with Image.open(ph) as im:
        assert im.height > 2 * im.width                    # three panels, one above another
    assert tuple(fig.get_size_inches()) == size            # the figure is left as it was
    assert [a.get_subplotspec().colspan.start for a in axs.flat] == [0, 1, 2]


def test_phone_variant_is_deterministic(tmp_path):
    a = phone.phone_path(save_figure(_grid(2, 2)[0], "fig98_a", tmp_path)).read_bytes()
    b = phone.phone_path(save_figure(_grid(2, 2)[0], "fig98_b", tmp_path)).read_bytes()
    assert a == b


def test_small_figure_gets_none_and_a_stale_one_is_removed(tmp_path):
    apply_style()
    stale = tmp_path / "fig97_small.phone.png"
    stale.write_bytes(b"old")
    fig, ax = new_figure(figsize=(3.0, 2.2))
    ax.plot([0, 1], [0, 1])
    save_figure(fig, "fig97_small", tmp_path)
    assert not stale.exists()
    fig, _ = _grid(1, 3)
    save_figure(fig, "fig96_nophone", tmp_path, phone=False)
    assert not (tmp_path / "fig96_nophone.phone.png").exists()


@pytest.mark.parametrize("width,pt,expected", [(1400, 9.0, True), (500, 9.0, False),
                                               (600, float("nan"), False)])
def test_needs_phone(width, pt, expected):
    assert phone.needs_phone(width, pt, 130.0) is expected


def test_no_phone_variant_where_no_layout_is_legible(tmp_path):
    """A figure whose text alone is wider than the phone's column at 9 px (here one line
    of 120 characters) gets no phone variant rather than an illegible one."""
    fig, _ = _grid(1, 3)
    fig.text(0.0, 0.5, "x" * 120, fontsize=9)
    path = save_figure(fig, "fig95_crowded", tmp_path)
    assert _legible(path) > phone.PHONE_COLUMN_PX
    assert not phone.phone_path(path).exists()
