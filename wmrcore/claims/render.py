"""The verdicts rendered for the book: the claims table and the few-line summary, and
:func:`typeset`, the criteria files' ASCII set in the book's characters."""

from __future__ import annotations

import re
from collections.abc import Sequence

from ..reporting import cell as _cell
from ..reporting import markdown_table
from .engine import Verdict
from .registry import VERDICTS

__all__ = ["table_markdown", "summary_markdown", "typeset"]

#: ASCII of the criteria files (``data/paper/claims.json``, written as plain text) → the
#: characters the book prints; the meaning of no criterion changes.
_ASCII = ((re.compile(r"\bCPhi"), "CΦ"), (re.compile(r"\+-"), "±"),
          (re.compile(r"\bsqrt\("), "√("), (re.compile(r"RMS\^2"), "RMS²"),
          (re.compile(r"(?<![\w.])1/2 t_f"), "½ t_f"),
          (re.compile(r"(?<![\w.])1 - (?=[√C])"), "1 − "))
#: A run of three or more capitalised words (a label written in capitals).
_CAPITALS = re.compile(r"\b[A-Z][A-Z0-9]*(?:\s+[A-Z][A-Z0-9.]*){2,}\b")


def typeset(text: str) -> str:
    """``text`` of a criteria file as the book prints it: CΦ for ``CPhi``, ± for ``+-``,
    √ for ``sqrt``, and a label in capitals ("REVISED AFTER RESULTS WERE SEEN") in plain
    lower case ("V2" → "v2"); a run of acronyms stays."""
    for pat, rep in _ASCII:
        text = pat.sub(rep, text)
    def plain(m: re.Match) -> str:
        words = m.group(0).split()
        if not any(len(w) >= 5 and w.isalpha() for w in words):   # a run of acronyms
            return m.group(0)
        return m.group(0).lower()
    return _CAPITALS.sub(plain, text)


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


