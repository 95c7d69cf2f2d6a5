"""The phone variant of a figure: the same figure, its panels stacked in one column.

A figure whose smallest text would be shown below :data:`~wmrcore.plotting.legibility.LEGIBLE_PX`
in a phone's text column (:data:`PHONE_COLUMN_PX`) gets a second PNG beside it,
``<name>.phone.png``, drawn from the same figure object in the same notebook run (a copy
of it, so the figure itself is left as it was): every panel in its own row, in reading
order (row by row of the original grid), the figure narrowed to a width at which its
smallest text is legible on the phone, legends re-flowed into as many columns as fit,
long titles wrapped. The book serves it with a ``<picture>`` media query
(``book/_ext/wmr_figures.py``): one figure, one number, one caption.
"""

from __future__ import annotations

import io
import math
import pickle
import textwrap
import warnings
from pathlib import Path

import matplotlib.pyplot as plt

from .legibility import DPI_KEY, LEGIBLE_PX, MIN_FONT_KEY, legibility_metadata

__all__ = ["PHONE_COLUMN_PX", "PHONE_MAX_WIDTH_PX", "phone_path", "needs_phone",
           "stacked_copy", "save_phone_variant"]

#: the text column a phone shows figures in [CSS px]: a 390 px screen less the theme's
#: padding (2 × 16 px) and a margin for the figure's own border
PHONE_COLUMN_PX = 350
#: the book serves the phone variant on screens up to this width [CSS px]
PHONE_MAX_WIDTH_PX = 600
#: the phone variant is this much narrower than the width that just makes its smallest
#: text legible (``savefig(bbox_inches="tight")`` may add a little)
_SAFETY = 0.93
#: layouts tried before the last one is kept (each narrows by what was too wide)
_TRIES = 4
#: the narrowest phone variant tried [in]
_MIN_WIDTH_IN = 3.0
#: tick labels longer than this [characters] wrap in the phone variant
_WRAP = 26


def phone_path(path: str | Path) -> Path:
    """``<dir>/<name>.phone.png`` for the figure ``<dir>/<name>.png``."""
    p = Path(path)
    return p.with_name(p.stem + ".phone.png")


def needs_phone(width_px: float, font_pt: float, dpi: float) -> bool:
    """Whether a PNG ``width_px`` wide, saved at ``dpi`` with smallest text ``font_pt``,
    shows that text below 9 px when fitted to :data:`PHONE_COLUMN_PX`."""
    if not (font_pt > 0 and dpi > 0 and width_px > 0):
        return False
    legible = width_px * LEGIBLE_PX / (font_pt * dpi / 72.0)
    return legible > PHONE_COLUMN_PX


def _panels(fig) -> list[list]:
    """The figure's panels in reading order, each the list of axes on one grid cell (an
    axes and its twins share their cell)."""
    cells: dict = {}
    for ax in fig.axes:
        ss = ax.get_subplotspec()
        if ss is None or not ax.get_visible():
            continue
        key = (ss.rowspan.start, ss.colspan.start, ss.rowspan.stop, ss.colspan.stop,
               id(ss.get_gridspec()))
        cells.setdefault(key, []).append(ax)
    return [cells[k] for k in sorted(cells, key=lambda k: k[:4])]


def _fit_legend(leg, width_px: float, dpi: float, renderer) -> None:
    """Replace the figure legend ``leg`` by one with the most columns (at most its own)
    that keep it inside ``width_px``, its labels wrapped where one alone is wider
    (matplotlib builds a legend's box once, so ``set_ncols`` alone would not move its
    entries); an axes legend is left as it is."""
    fig = leg.get_figure(root=False)
    handles = list(leg.legend_handles)
    if not handles or leg.axes is not None or leg not in fig.legends:
        return
    labels = [t.get_text() for t in leg.texts]
    fs = leg._fontsize
    title = leg.get_title().get_text()
    where = {"upper": "outside upper center", "right": "outside right upper",
             "left": "outside left upper"}.get(leg._outside_loc or "", "outside lower center")
    char_px = 0.55 * fs * dpi / 72.0
    chars = max(12, int((width_px - 4 * fs * dpi / 72.0) / char_px))
    labels = [textwrap.fill(t, chars) if len(t) > chars else t for t in labels]
    ncols = min(len(handles), max(1, leg._ncols))
    leg.remove()
    for ncol in range(ncols, 0, -1):
        new = fig.legend(handles, labels, loc=where, ncol=ncol, fontsize=fs,
                         title=title or None, title_fontsize=fs)
        if ncol == 1 or new.get_window_extent(renderer).width <= width_px:
            return
        new.remove()


def stacked_copy(fig, font_pt: float, dpi: float, width_in: float | None = None):
    """A copy of ``fig`` laid out for a phone: panels stacked, ``width_in`` wide (by
    default the width at which the smallest text, ``font_pt`` at ``dpi``, is legible in
    :data:`PHONE_COLUMN_PX`).

    Returns the copy (a new Figure; close it after saving).
    """
    from matplotlib.gridspec import GridSpec

    old_w, old_h = fig.get_size_inches()
    panels = _panels(fig)
    # sizes of the panels in the original, in inches, before the copy moves them
    sizes = []
    for cell in panels:
        pos = cell[0].get_position()
        sizes.append((max(pos.width * old_w, 0.5), max(pos.height * old_h, 0.5)))
    new = pickle.loads(pickle.dumps(fig))
    panels = _panels(new)
    if width_in is None:
        width_in = _SAFETY * PHONE_COLUMN_PX * (font_pt * dpi / 72.0) / LEGIBLE_PX / dpi
        width_in = min(width_in, old_w)
    n = len(panels)
    heights = []
    for (w, h) in sizes:
        aspect = h / w
        heights.append(min(max(aspect * width_in * 0.7, 1.5), 1.1 * width_in) + 0.7)
    extra = max(0.0, old_h - max((h for _, h in sizes), default=0.0) - 0.75)
    height_in = sum(heights) + min(extra, 2.0) + (0.3 if n > 1 else 0.0)
    if n > 1:
        engine = new.get_layout_engine()
        gs = GridSpec(n, 1, figure=new, height_ratios=heights)
        last = panels[-1][0].get_xlabel()
        for i, cell in enumerate(panels):
            for j, ax in enumerate(cell):
                ax.set_subplotspec(gs[i, 0])
                if j:
                    continue        # a twin keeps its own (right or top) tick labels
                # grid sharing hid inner tick labels: each stacked panel shows its own
                ax.xaxis.set_tick_params(labelbottom=True)
                ax.yaxis.set_tick_params(labelleft=True)
                if not ax.get_xlabel() and last:
                    ax.set_xlabel(last)
        if engine is None:
            new.set_layout_engine("constrained")
    new.set_size_inches(width_in, max(height_in, 2.0), forward=False)
    for t in [new._suptitle, *(ax.title for ax in new.axes),
              *(ax._left_title for ax in new.axes), *(ax._right_title for ax in new.axes)]:
        if t is not None and t.get_text():
            t.set_wrap(True)
    # long category labels (a forest plot's claims) wrap, so the data keep some width
    for ax in new.axes:
        labels = [t.get_text() for t in ax.get_yticklabels()]
        if any(len(t) > _WRAP for t in labels):
            ax.set_yticks(ax.get_yticks(), [textwrap.fill(t, _WRAP) for t in labels])
    renderer = new.canvas.get_renderer()
    for leg in list(new.legends):
        if leg is not None:
            _fit_legend(leg, width_in * new.dpi, new.dpi, renderer)
    engine = new.get_layout_engine()
    if engine is not None and engine.__class__.__name__ == "TightLayoutEngine":
        new.tight_layout()
    elif engine is None or not hasattr(engine, "execute"):
        new.set_layout_engine("constrained")
    return new


def save_phone_variant(fig, path: str | Path, font_pt: float, dpi: float,
                       width_px: float) -> Path | None:
    """Write ``<name>.phone.png`` beside ``path`` when the figure needs one
    (:func:`needs_phone`) and a stacked layout of it is legible in the column; returns its
    path, or None (an older phone variant of the same name is removed, so the book never
    serves a stale one)."""
    out = phone_path(path)
    if not needs_phone(width_px, font_pt, dpi) or not math.isfinite(font_pt):
        out.unlink(missing_ok=True)
        return None
    from PIL import Image


    width_in = None
    for _ in range(_TRIES):
        # a layout that matplotlib could not fit (axes collapsed to nothing) is a failed
        # attempt, recorded here rather than printed into the notebook
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            new = stacked_copy(fig, font_pt, dpi, width_in)
            try:
                meta = legibility_metadata(new, dpi)
                buf = io.BytesIO()
                new.savefig(buf, format="png", dpi=dpi, metadata={"Software": None, **meta})
                width_in = float(new.get_size_inches()[0])
            finally:
                plt.close(new)
        collapsed = any("collapsed" in str(w.message) for w in caught)
        with Image.open(io.BytesIO(buf.getvalue())) as im:
            saved_px = im.width
        pt, d = float(meta[MIN_FONT_KEY]), float(meta[DPI_KEY])
        if not needs_phone(saved_px, pt, d) and not collapsed:
            break
        # bbox_inches="tight" kept text outside the axes (long tick labels, a legend
        # beside the axes): narrow the figure by what is too wide and lay it out again
        legible = saved_px * LEGIBLE_PX / (pt * d / 72.0)
        if width_in <= _MIN_WIDTH_IN:
            break           # narrower would leave the axes no room: keep this layout
        width_in = max(_MIN_WIDTH_IN, width_in * _SAFETY * PHONE_COLUMN_PX / legible)
    if collapsed or needs_phone(saved_px, pt, d):
        # no layout of this figure reaches 9 px in the column (a single panel crowded
        # with labels): no phone variant, the figure scrolls in the column as before
        out.unlink(missing_ok=True)
        return None
    out.write_bytes(buf.getvalue())
    return out
