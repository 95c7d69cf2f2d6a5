"""Tables for the book: every Markdown (and plain-text) table goes through ``tabulate``.

One place renders tables, so every snippet in ``book/generated/`` has the same shape: a
GitHub pipe table (``| a | b |`` with a ``|---|`` rule under the header), cells padded to
their column's width.  Cells are strings as the caller formatted them — numbers are never
re-parsed or re-rounded here (``disable_numparse``).

``tabulate`` is imported when a table is rendered, not with this module: the library's
core (the controllers, the simulator, the MCE) imports this module and runs in a light
install without the extra ``[book]``.

Numbers inside sentences (the reasons given for a verdict) go through :func:`stable`: three
significant digits, because the digits beyond differ between machines (book chapter
Reproducibility) — the values in the result files keep their full precision.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

from .errors import missing_extra

__all__ = ["cell", "markdown_table", "text_table", "stable"]

_SUPERSCRIPT = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")


def stable(x: float, sig: int = 3, *, sign: bool = False) -> str:
    """``x`` printed to ``sig`` significant digits, for a number inside a sentence.

    The digits beyond the third of a measured number differ between machines (their
    last bits do, and chaotic MCE trials amplify them), so a reason prints only those
    that are stable.  The value is rounded correctly (``format(x, ".{sig-1}e")``) and
    written with its trailing zeros, so the printed digits say how many are meant:
    ``13.5``, ``635``, ``50.0``, ``0.0123``; from ``10**sig`` on and below 10⁻⁴ as
    ``1.23 × 10³``, ``3.50 × 10⁵``, ``1.23 × 10⁻⁵`` — never with padded zeros
    (``1230``), so the last printed digit is always the last significant one and the
    reproducibility check's "one unit of the last printed digit"
    (:func:`wmrcore.pipeline.compare.compare_text`) is one unit of digit ``sig``.  Zero
    prints as ``0``, infinities as ``inf`` / ``-inf``.

    Parameters
    ----------
    x : float
        The number (not NaN).
    sig : int
        Significant digits, ≥ 1 (default 3).
    sign : bool
        Write ``+`` before a positive number (a change: ``+13.5``); default False.

    Raises
    ------
    ValueError
        If ``x`` is NaN or not a real number, or ``sig`` is not an integer ≥ 1.
    """
    if isinstance(sig, bool) or not isinstance(sig, int) or sig < 1:
        raise ValueError(f"sig must be an integer >= 1, got {sig!r}")
    try:
        v = float(x)
    except (TypeError, ValueError):
        raise ValueError(f"x must be a real number, got {x!r}") from None
    if math.isnan(v):
        raise ValueError("x must be a number, got nan")
    plus = "+" if sign and v > 0 else ""
    if math.isinf(v):
        return plus + ("inf" if v > 0 else "-inf")
    if v == 0.0:
        return "0"
    mantissa, exp_s = format(v, f".{sig - 1}e").split("e")
    e = int(exp_s)
    if e >= sig or e < -4:
        return f"{plus}{mantissa} × 10{str(e).translate(_SUPERSCRIPT)}"
    r = float(format(v, f".{sig - 1}e"))
    decimals = max(sig - 1 - e, 0)
    return f"{plus}{r:.{decimals}f}"


def _tabulate() -> Any:
    """``tabulate.tabulate``, or an ``ImportError`` naming the extra that installs it."""
    try:
        from tabulate import tabulate
    except ImportError as exc:
        raise missing_extra("tabulate", "book", "rendering a table") from exc
    return tabulate


def cell(value: Any) -> str:
    """A value made safe for one Markdown table cell: ``|`` escaped, newlines to spaces."""
    return str(value).replace("|", "\\|").replace("\n", " ")


def markdown_table(header: Sequence[Any], rows: Sequence[Sequence[Any]],
                   align: Sequence[str] | None = None) -> str:
    """A GitHub/MyST pipe table of already formatted cells, ending in a newline.

    Parameters
    ----------
    header : sequence
        Column titles.
    rows : sequence of sequences
        One sequence of cells per row, each as long as ``header``.  Cells are used as
        given (``str``); escape a literal ``|`` inside a cell with :func:`cell`.
    align : sequence of {"left", "right", "center"}, optional
        Per-column alignment; by default no alignment is declared (``|---|``).

    Raises
    ------
    ValueError
        If a row's length differs from the header's, or ``align`` names an unknown
        alignment or has the wrong length.
    """
    header = [str(h) for h in header]
    body = [[str(c) for c in r] for r in rows]
    for i, r in enumerate(body):
        if len(r) != len(header):
            raise ValueError(f"row {i} has {len(r)} cells, the header {len(header)}")
    tabulate = _tabulate()
    if align is None:
        return tabulate(body, headers=header, tablefmt="github", disable_numparse=True) + "\n"
    align = list(align)
    if len(align) != len(header) or any(a not in ("left", "right", "center") for a in align):
        raise ValueError(f"align must give 'left', 'right' or 'center' for each of the "
                         f"{len(header)} columns, got {align}")
    return tabulate(body, headers=header, tablefmt="pipe", disable_numparse=True,
                    colalign=align) + "\n"


def text_table(rows: Sequence[Sequence[Any]]) -> str:
    """A plain-text table (for printing in a notebook): columns left-aligned, padded and
    separated by two blanks; no header rule, no trailing blanks; ends in a newline."""
    body = [[str(c) for c in r] for r in rows]
    if not body:
        return ""
    text = _tabulate()(body, tablefmt="plain", disable_numparse=True, stralign="left")
    return "\n".join(ln.rstrip() for ln in text.splitlines()) + "\n"
