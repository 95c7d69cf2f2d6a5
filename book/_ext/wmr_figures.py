"""Sphinx extension of the wmr-interp book: every figure shown large enough to read.

``wmrcore.plotting.save_figure`` records in each PNG the smallest font size of the figure
[pt] and its resolution [dpi] (text chunks ``wmr:min_font_pt``, ``wmr:dpi``). A figure
``W`` pixels wide whose smallest text is ``s`` pixels in the file shows that text at
9 px or more (:data:`wmrcore.plotting.legibility.LEGIBLE_PX`) whenever it is displayed at
least ``W · 9 / s`` CSS pixels wide. On ``html-page-context`` every ``<img>`` whose
PNG carries the record gets that width as its ``min-width`` (CSS variable
``--wmr-legible``; class ``wmr-legible``). Where the notebook also saved a phone variant
``<name>.phone.png`` (panels stacked, :mod:`wmrcore.plotting.phone`), the image is wrapped
in a ``<picture>`` whose ``<source>`` serves it on screens up to 600 px, with its own
legible width (``--wmr-legible-phone``): one figure, one caption;
``book/_static/wmr.css`` lets the figure scroll sideways inside its column where the
column (a phone) is narrower, instead of shrinking the text below 9 px; on wide screens a
figure wider than :data:`WIDE_PX` (class ``wmr-wide``) extends into the right margin,
as the theme's ``full-width`` content does.
"""

from __future__ import annotations

import math
import re
import shutil
from pathlib import Path
from typing import Any

from PIL import Image

from wmrcore.plotting.legibility import DPI_KEY, LEGIBLE_PX, MIN_FONT_KEY
from wmrcore.plotting.phone import PHONE_COLUMN_PX

#: the phone variant of ``<name>.png`` (:mod:`wmrcore.plotting.phone`), served on screens
#: up to PHONE_MAX_PX wide
PHONE_SUFFIX = ".phone.png"
PHONE_MAX_PX = 600
#: a figure whose legible width exceeds this [CSS px] (about the text column at 1400 px)
#: gets the class ``wmr-wide``: on wide screens it extends into the right margin
WIDE_PX = 720
_FIGURE = re.compile(r"(<figure\b[^>]*>).*?</figure>", re.S)
_IMG = re.compile(r'<img\b[^>]*\bsrc="([^"]*?_images/[^"/]+?\.png)"[^>]*>')


def legible_width(png: Path) -> int | None:
    """Smallest display width [CSS px] at which the figure's smallest text is
    :data:`LEGIBLE_PX`; None for a PNG without the metadata."""
    with Image.open(png) as im:
        info = dict(getattr(im, "text", {}) or {})
        width = im.width
    try:
        pt, dpi = float(info[MIN_FONT_KEY]), float(info[DPI_KEY])
    except (KeyError, ValueError):
        return None
    if not (pt > 0 and dpi > 0):
        return None
    return math.ceil(width * LEGIBLE_PX / (pt * dpi / 72.0))


def _size_images(app: Any, pagename: str, templatename: str, context: dict,
                 doctree: Any) -> None:
    body = context.get("body")
    if not body or "_images/" not in body:
        return
    # the builder copies each image to _images/<name>; map the name back to its source
    sources = {dest: src for src, dest in getattr(app.builder, "images", {}).items()}

    def repl(m: re.Match) -> str:
        tag = m.group(0)
        src = sources.get(Path(m.group(1)).name)
        if src is None:
            return tag
        png = Path(app.srcdir) / src
        w = legible_width(png)
        if w is None or "wmr-legible" in tag:
            return tag
        phone = png.with_name(png.stem + PHONE_SUFFIX)
        wp = legible_width(phone) if phone.is_file() else None
        if wp is not None and wp > PHONE_COLUMN_PX:
            wp = None           # not legible in a phone's column either: not served
        style = f"--wmr-legible: {w}px" + (f"; --wmr-legible-phone: {wp}px" if wp else "")
        attrs = f'style="{style}" data-legible-width="{w}" data-source="{src}" '
        if wp:
            attrs += f'data-legible-phone="{wp}" '
        tag = tag.replace("<img ", f"<img {attrs}", 1)
        tag = (tag.replace('class="', 'class="wmr-legible ', 1) if 'class="' in tag
               else tag.replace("<img ", '<img class="wmr-legible" ', 1))
        if not wp:
            return tag
        # the phone variant beside the image in _images/, served by a media query
        # (named after the image's name in _images, which Sphinx numbers when two
        # figures share a file name: ext_x.png and ext_x1.png for the full-size run's)
        name = Path(m.group(1)).stem + PHONE_SUFFIX
        dest = Path(app.builder.outdir) / "_images" / name
        dest.parent.mkdir(parents=True, exist_ok=True)
        if not dest.is_file() or dest.read_bytes() != phone.read_bytes():
            shutil.copyfile(phone, dest)
        url = m.group(1)[: -len(Path(m.group(1)).name)] + name
        return (f'<picture><source media="(max-width: {PHONE_MAX_PX}px)" srcset="{url}">'
                f"{tag}</picture>")

    body = _IMG.sub(repl, body)

    def widen(m: re.Match) -> str:
        ws = [int(w) for w in re.findall(r'data-legible-width="(\d+)"', m.group(0))]
        if not ws or max(ws) <= WIDE_PX or "wmr-wide" in m.group(1):
            return m.group(0)
        head = m.group(1)
        head = (head.replace('class="', 'class="wmr-wide ', 1) if 'class="' in head
                else head.replace("<figure", '<figure class="wmr-wide"', 1))
        # the figure's own legible width, from which wmr.css sizes it on wide screens
        head = head.replace("<figure", f'<figure style="--wmr-legible: {max(ws)}px"', 1)
        return head + m.group(0)[len(m.group(1)):]

    context["body"] = _FIGURE.sub(widen, body)


def setup(app: Any) -> dict[str, Any]:
    app.connect("html-page-context", _size_images)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
