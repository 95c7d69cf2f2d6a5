"""The criteria files' ASCII set in the book's characters (:func:`typeset`)."""

from __future__ import annotations

import re

__all__ = ["typeset"]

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
