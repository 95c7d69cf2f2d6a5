"""The claims registry ``data/paper/claims.json``: loading it, its verdicts, the v1 criteria.

The claims are *data*: the registry types each claim once — where the paper makes it,
its number or wording, the result files it is judged on, and the criterion of each
verdict under each criteria version (v1, fixed before any result was read; v2 and v3,
written after results were seen, and saying so).  The v1 criteria are the registry's
``claims``; :func:`criteria_markdown` renders them.
"""

from __future__ import annotations

import os
from collections.abc import Collection, Mapping
from pathlib import Path
from typing import Any

from .. import paper
from ..outcome import Outcome
from .typeset import typeset

__all__ = ["CLAIMS_FILE", "VERDICTS", "INTERPOLATION", "COMPARISON", "ALL", "V1_KINDS",
           "load_claims", "check_claims", "criteria_markdown"]

CLAIMS_FILE = paper.CLAIMS_FILE
VERDICTS = (Outcome.REPRODUCED, Outcome.PARTLY, Outcome.NOT_REPRODUCED)
INTERPOLATION = paper.INTERPOLATION
COMPARISON = paper.COMPARISON
ALL = paper.CONTROLLERS


#: The kinds of the v1 criteria (``claims`` of the registry; their verdicts are the frozen
#: record :func:`wmrcore.claims.records.v1_verdicts`).
V1_KINDS = ("table1_minima", "table1_gains", "fraction_below_min", "seed_ordering", "extreme",
            "ratio", "improvement", "sample_size", "convergence")


def load_claims(path: str | os.PathLike[str] | None = None) -> dict[str, Any]:
    """Read the claims registry (default ``data/paper/claims.json``) and check its shape."""
    path = Path(path) if path is not None else CLAIMS_FILE
    if not path.exists():
        raise ValueError(f"claims registry {path} does not exist")
    reg = paper.claims_registry(path)
    check_claims(reg.get("claims", []), V1_KINDS, str(path))
    return reg


def check_claims(claims: Any, kinds: Collection[str], where: str) -> None:
    """Every claim has a unique id, the fields a verdict needs, a known ``kind`` and a
    criterion text; ``ValueError`` naming ``where`` and the claim otherwise."""
    ids = [c.get("id") for c in claims]
    if not ids or len(set(ids)) != len(ids):
        raise ValueError(f"{where}: claims need unique ids, got {ids}")
    for c in claims:
        for key in ("short", "where", "paper", "kind", "inputs", "criterion"):
            if key not in c:
                raise ValueError(f"{where}: claim {c['id']!r} lacks {key!r}")
        if c["kind"] not in kinds:
            raise ValueError(f"{where}: claim {c['id']!r} has unknown kind {c['kind']!r} "
                             f"(known: {', '.join(sorted(kinds))})")
        if "text" not in c["criterion"]:
            raise ValueError(f"{where}: claim {c['id']!r} has no criterion text")



def criteria_markdown(registry: Mapping[str, Any] | None = None) -> str:
    """The v1 criteria of every claim as a Markdown list, after the registry's definitions
    of the verdict words and its note on the costs."""
    reg = registry if registry is not None else load_claims()
    lines = ["Verdicts: " + "; ".join(f"**{k}** — {v}" for k, v in reg["verdicts"].items())
             + ".", "", f"Costs: {reg.get('cost_key_note', '')}", ""]
    for c in reg["claims"]:
        inputs = ", ".join(f"`{i}`" for i in c["inputs"]) or "none (computed from eq. 20)"
        lines.append(f"- **{c['short']}** ({c['where']}; inputs {inputs}): "
                     f"{c['criterion']['text']}")
    return typeset("\n".join(lines) + "\n")
