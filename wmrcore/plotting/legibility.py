"""The legibility record of a saved figure: the smallest text a reader is asked to read,
the smallest font size of a figure and the PNG text chunks that carry it, from which the
book sizes each image (and its browser test checks it)."""

from __future__ import annotations

import matplotlib

__all__ = ["LEGIBLE_PX", "MIN_FONT_KEY", "DPI_KEY", "min_font_pt", "rendered_font_px",
           "legibility_metadata"]

#: Smallest text size a reader is asked to read, in CSS pixels, wherever a figure is shown
#: (the book's browser test applies it at 1400 px and 390 px windows).
LEGIBLE_PX = 9.0
#: PNG text-chunk keys written by :func:`~wmrcore.plotting.style.save_figure`: the
#: smallest font size [pt] of any visible text of the figure, and the resolution it was
#: saved at [dots per inch].
MIN_FONT_KEY = "wmr:min_font_pt"
DPI_KEY = "wmr:dpi"


def min_font_pt(fig) -> float:
    """Smallest font size [pt] of any visible, non-empty text of ``fig`` (titles, labels,
    tick labels, legends, annotations); ``nan`` for a figure without text."""
    from matplotlib.text import Text

    fig.canvas.draw()                      # tick labels exist only once drawn
    sizes = [t.get_fontsize() for t in fig.findobj(Text)
             if t.get_visible() and t.get_text().strip()
             and (t.axes is None or t.axes.get_visible())]
    return float(min(sizes)) if sizes else float("nan")


def rendered_font_px(font_pt: float, dpi: float, natural_px: float,
                     displayed_px: float) -> float:
    """Size [CSS px] of ``font_pt`` text of a PNG saved at ``dpi`` and ``natural_px`` wide
    when a page shows it ``displayed_px`` wide: ``font_pt · dpi/72 · displayed/natural``.

    A figure is legible where this is at least :data:`LEGIBLE_PX` for its smallest text
    (:func:`min_font_pt`); e.g. 9 pt text saved at 130 dpi (16.25 px in the file) stays
    legible down to 55 % of the file's width.
    """
    return float(font_pt) * float(dpi) / 72.0 * float(displayed_px) / float(natural_px)


def legibility_metadata(fig, dpi: float | None = None) -> dict[str, str]:
    """The PNG text chunks that :func:`~wmrcore.plotting.style.save_figure` writes
    (:data:`MIN_FONT_KEY`, :data:`DPI_KEY`), from which a page's smallest rendered text
    is computed."""
    if dpi is None:
        dpi = matplotlib.rcParams["savefig.dpi"]
        if dpi == "figure":
            dpi = fig.dpi
    d = float(dpi)
    return {MIN_FONT_KEY: f"{min_font_pt(fig):.2f}", DPI_KEY: f"{d:g}"}
