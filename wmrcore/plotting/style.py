"""One figure style for the whole book, and saving figures by paper-figure name."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

from pathlib import Path  # noqa: E402

import matplotlib.pyplot as plt  # noqa: E402

from .legibility import DPI_KEY, MIN_FONT_KEY, legibility_metadata  # noqa: E402

__all__ = ["apply_style", "save_figure", "CONTROLLER_COLORS", "controller_color", "new_figure",
           "CONTROLLER_LINESTYLES", "CONTROLLER_MARKERS", "controller_style",
           "legend_below", "legend_right"]

#: A fixed colour per controller, the same in every figure.
CONTROLLER_COLORS = {
    "C1": "#1f77b4", "C2": "#ff7f0e", "C3": "#2ca02c",
    "C4": "#d62728", "C5": "#9467bd", "C6": "#8c564b",
    "reference": "#000000",
}

#: A fixed line style per controller: with the colour, six controllers stay apart in print
#: (greyscale) and for colour-blind readers.
CONTROLLER_LINESTYLES = {
    "C1": "-", "C2": (0, (6, 2)), "C3": (0, (1, 1.5)),
    "C4": (0, (6, 2, 1, 2)), "C5": (0, (3, 1.5, 1, 1.5, 1, 1.5)), "C6": (0, (10, 3)),
}
#: A fixed marker per controller (drawn sparsely, ``markevery``).
CONTROLLER_MARKERS = {"C1": "o", "C2": "s", "C3": "^", "C4": "v", "C5": "D", "C6": "X"}

_STYLE = {
    "figure.figsize": (7.0, 4.2),
    "figure.dpi": 100,
    "savefig.dpi": 130,
    "savefig.bbox": "tight",
    "font.size": 10,
    "axes.titlesize": 11,
    "axes.labelsize": 10,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "legend.fontsize": 9,
    "legend.frameon": False,
    "lines.linewidth": 1.4,
    "svg.hashsalt": "wmr-interp",
    "path.simplify": True,
}


def apply_style() -> None:
    """Apply the book's matplotlib style (call once at the top of a notebook)."""
    matplotlib.rcParams.update(_STYLE)


def controller_color(name: str) -> str:
    """The book's colour for a controller (grey for unknown names)."""
    return CONTROLLER_COLORS.get(name, "#7f7f7f")


def controller_style(name: str, markevery: int | float | None = None,
                     markersize: float = 4.0) -> dict:
    """Keyword arguments for ``Axes.plot`` that identify a controller: colour, line style
    and (with ``markevery``) a marker; unknown names (user controllers) get grey, solid,
    and a star."""
    kw: dict = {"color": controller_color(name),
                "linestyle": CONTROLLER_LINESTYLES.get(name, "-")}
    if markevery is not None:
        kw.update(marker=CONTROLLER_MARKERS.get(name, "*"), markevery=markevery,
                  markersize=markersize, markerfacecolor="white",
                  markeredgecolor=controller_color(name), markeredgewidth=1.0)
    return kw


def legend_below(fig, handles=None, labels=None, ncol: int = 4, **kwargs):
    """A figure legend below all axes (never over data); returns the legend."""
    if handles is None:
        handles, labels = _collect(fig)
    kwargs.setdefault("fontsize", 9)
    return fig.legend(handles, labels, loc="outside lower center", ncol=ncol, **kwargs)


def legend_right(ax, **kwargs):
    """The axes' legend outside its right edge (never over data); returns the legend."""
    kwargs.setdefault("fontsize", 9)
    return ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0,
                     **kwargs)


def _collect(fig):
    seen: dict = {}
    for ax in fig.axes:
        for h, lab in zip(*ax.get_legend_handles_labels(), strict=True):
            if lab and not lab.startswith("_") and lab not in seen:
                seen[lab] = h
    return list(seen.values()), list(seen.keys())


def new_figure(nrows: int = 1, ncols: int = 1, **kwargs):
    """``plt.subplots`` with the book style applied."""
    apply_style()
    return plt.subplots(nrows, ncols, **kwargs)


def save_figure(fig, name: str, outdir: str | Path, phone: bool = True) -> Path:
    """Save ``fig`` as ``<outdir>/<name>.png`` (name should start with ``figNN_``).

    PNG metadata carries no timestamp, so the same figure gives the same bytes. It does
    carry the smallest font size of the figure and its resolution
    (:func:`~wmrcore.plotting.legibility.legibility_metadata`): the book sizes each image
    from them so that no text is shown smaller than
    :data:`~wmrcore.plotting.legibility.LEGIBLE_PX`, and its browser test checks it.

    With ``phone`` (the default), a figure too wide to be legible in a phone's column
    also gets ``<name>.phone.png``, its panels stacked in one column
    (:func:`wmrcore.plotting.phone.save_phone_variant`); the book serves it on phones.
    """
    out = Path(outdir)
    out.mkdir(parents=True, exist_ok=True)
    path = out / (name if name.endswith(".png") else name + ".png")
    meta = legibility_metadata(fig)
    fig.savefig(path, metadata={"Software": None, **meta})
    if phone:
        from PIL import Image

        from .phone import save_phone_variant

        with Image.open(path) as im:
            width = im.width
        save_phone_variant(fig, path, float(meta[MIN_FONT_KEY]), float(meta[DPI_KEY]), width)
    return path
