"""The verdicts rendered for the book: the claims table and the few-line summary."""

from __future__ import annotations

from collections.abc import Sequence

from ..reporting import cell as _cell
from ..reporting import markdown_table
from .engine import Verdict
from .registry import VERDICTS

__all__ = ["table_markdown", "summary_markdown"]

def table_markdown(verdicts: Sequence[Verdict]) -> str:
    """The claims table: where, the paper's value, ours, verdict and reason."""
    rows = [[_cell(x) for x in (v.short, v.where, v.paper, v.ours, f"**{v.verdict}**",
                                v.reason)] for v in verdicts]
    return markdown_table(["Claim", "Where", "Paper", "Ours", "v1 verdict", "Reason"], rows)


def summary_markdown(verdicts: Sequence[Verdict]) -> str:
    """A few lines for the book's first page: counts and the claims by verdict."""
    n = len(verdicts)
    by = {k: [v.short for v in verdicts if v.verdict == k]
          for k in (*VERDICTS, "pending")}
    head = (f"Of the paper's {n} checked claims, **{len(by['reproduced'])} reproduced**, "
            f"**{len(by['partly'])} partly** and **{len(by['not reproduced'])} did not "
            "reproduce**" + (f" ({len(by['pending'])} pending)" if by["pending"] else "")
            + ".")
    lines = [head, ""]
    for k in (*VERDICTS, "pending"):
        if by[k]:
            lines.append(f"- *{k}*: " + "; ".join(by[k]) + ".")
    return "\n".join(lines) + "\n"


